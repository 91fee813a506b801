#include "supervisor.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <thread>

namespace gp {

int runSupervised(const std::function<int()>& work, double timeout_s, std::string* message) {
  message->clear();
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);  // buffered output must not be written twice
  const pid_t pid = fork();
  if (pid < 0) {
    *message = std::string("cannot start a worker process (") + std::strerror(errno) + ")";
    return kSupervisorCrash;
  }
  if (pid == 0) {
    int code = 3;
    try {
      code = work();
    } catch (const std::exception& e) {
      std::cerr << "gltf-preview: worker failed: " << e.what() << "\n";
    }
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    // _exit: the worker's GL and library teardown at exit is not worth waiting for.
    _exit(code);
  }
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      *message = std::string("lost the worker process (") + std::strerror(errno) + ")";
      return kSupervisorCrash;
    }
    if (Clock::now() >= deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", timeout_s);
      *message = std::string("the render took longer than --timeout ") + buf + " s and was stopped";
      return kSupervisorTimeout;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    *message = std::string("the render crashed (signal ") + std::to_string(sig) + (name ? std::string(" SIG") + name : "") +
               ")";
    return kSupervisorCrash;
  }
  *message = "the worker process ended in an unknown state";
  return kSupervisorCrash;
}

void applyTestHooks(const std::string& input) {
  const char* match = std::getenv("GP_TEST_MATCH");
  if (match && *match && input.find(match) == std::string::npos) return;
  if (const char* v = std::getenv("GP_TEST_STALL_MS")) {
    char* end = nullptr;
    const long ms = std::strtol(v, &end, 10);
    if (*v && *end == '\0' && ms > 0 && ms < 3600 * 1000) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  }
  // SIGABRT, not SIGSEGV: AddressSanitizer turns a SEGV into its own report and exit.
  if (std::getenv("GP_TEST_CRASH")) raise(SIGABRT);
}

}  // namespace gp
