// Test helper: runs a command on a kernel that seems to lack Landlock or seccomp filters.
//   gp_without_kernel_feature landlock|seccomp COMMAND ARGS...
// installs a seccomp filter that answers landlock_create_ruleset (or seccomp) with ENOSYS,
// as a kernel built without it does, then execs COMMAND with it inherited.
#include <seccomp.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s landlock|seccomp COMMAND ARGS...\n", argv[0]);
    return 1;
  }
  const std::string feature = argv[1];
  int nr = -1;
  if (feature == "landlock") nr = SCMP_SYS(landlock_create_ruleset);
  else if (feature == "seccomp") nr = SCMP_SYS(seccomp);
  if (nr < 0) {
    std::fprintf(stderr, "%s: unknown feature %s\n", argv[0], argv[1]);
    return 1;
  }
  scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ALLOW);
  if (!ctx || prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 || seccomp_rule_add(ctx, SCMP_ACT_ERRNO(ENOSYS), nr, 0) != 0 ||
      seccomp_load(ctx) != 0) {
    std::fprintf(stderr, "%s: cannot install the filter\n", argv[0]);
    return 1;
  }
  seccomp_release(ctx);
  execvp(argv[2], argv + 2);
  std::fprintf(stderr, "%s: cannot run %s (%s)\n", argv[0], argv[2], std::strerror(errno));
  return 127;
}
