// Built only in the sanitizer build (GP_SANITIZE=ON). It does, on purpose, what the
// sanitizer run must catch, with Mesa loaded and llvmpipe's threads running as in a
// render, so that tests/sanitizer/canary.sh can check that the run would see it:
//   gp_sanitizer_canary leak   loses one allocation made by the project's own code
//   gp_sanitizer_canary ubsan  overflows a signed integer
// A suppression in tests/lsan.supp that hid the project's code, or runtime options that
// switched a check off, make canary.sh fail.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "platform/headless_context.h"

namespace gp_canary {

__attribute__((noinline)) void loseAllocation() {
  void* volatile block = std::malloc(4242);
  std::memset(block, 7, 4242);
  block = nullptr;
}

__attribute__((noinline)) int overflow(int value) { return value + 1; }

}  // namespace gp_canary

int main(int argc, char** argv) {
  std::string mode = argc > 1 ? argv[1] : "";
  std::string err;
  auto context = gp::createHeadlessContext("auto", &err);
  if (!context) {
    std::fprintf(stderr, "gp_sanitizer_canary: %s\n", err.c_str());
    return 2;
  }
  if (mode == "leak") {
    gp_canary::loseAllocation();
    return 0;
  }
  if (mode == "ubsan") {
    volatile int big = 2147483647;
    return gp_canary::overflow(big) == 0 ? 0 : 1;
  }
  std::fprintf(stderr, "usage: gp_sanitizer_canary leak|ubsan\n");
  return 1;
}
