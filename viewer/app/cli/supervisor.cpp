#include "cli/supervisor.h"

#include <fcntl.h>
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
namespace {

int g_report_fd = -1;

// What a worker wrote to its report pipe before it ended: the denied call, "" when none.
std::string readReport(int fd) {
  std::string text;
  char buf[256];
  ssize_t n;
  while (text.size() < 4096 && (n = read(fd, buf, sizeof buf)) > 0) text.append(buf, size_t(n));
  for (char& c : text)
    if (c == '\n' || static_cast<unsigned char>(c) < 0x20) c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

int supervisorReportFd() { return g_report_fd; }

int runSupervised(const std::function<int()>& work, double timeout_s, std::string* message) {
  message->clear();
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);  // buffered output must not be written twice
  int report[2];
  if (pipe2(report, O_CLOEXEC | O_NONBLOCK) != 0) {
    *message = std::string("cannot start a worker process (pipe: ") + std::strerror(errno) + ")";
    return kSupervisorCrash;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    *message = std::string("cannot start a worker process (") + std::strerror(errno) + ")";
    close(report[0]);
    close(report[1]);
    return kSupervisorCrash;
  }
  if (pid == 0) {
    close(report[0]);
    g_report_fd = report[1];
    int code = kSupervisorCrash;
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
  close(report[1]);
  struct Closer {
    int fd;
    ~Closer() { close(fd); }
  } closer{report[0]};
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
    if (timeout_s > 0.0 && Clock::now() >= deadline) {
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
  if (const std::string denied = readReport(report[0]); !denied.empty()) {
    *message = "sandbox violation: " + denied;
    return kSupervisorCrash;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    // seccomp ends a process with SIGSYS for a call of another architecture.
    if (sig == SIGSYS) {
      *message = "sandbox violation: a call the filter kills (signal 31 SIGSYS)";
      return kSupervisorCrash;
    }
    const char* name = sigabbrev_np(sig);
    *message = std::string("the render crashed (signal ") + std::to_string(sig) + (name ? std::string(" SIG") + name : "") +
               ")";
    return kSupervisorCrash;
  }
  *message = "the worker process ended in an unknown state";
  return kSupervisorCrash;
}

}  // namespace gp
