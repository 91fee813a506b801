// Test support: runs the gltf-preview binary (GP_CLI) through the shell and captures its
// exit code and what `redirect` leaves on the pipe: stdout and stderr together by default,
// "2>/dev/null" for stdout only, "2>&1 >/dev/null" for stderr only.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace gp::test {

struct CliResult {
  int code = -1;  // exit status, or 128 + the signal that ended it
  bool signaled = false;  // a signal ended it
  std::string output;  // what the redirection sent to the pipe
};

// Runs `env BINARY args redirect`. `env` is prepended as shell variable assignments
// (e.g. "GP_EGL_LIBRARY=/x"); `redirect` is the shell redirection appended after args.
inline CliResult runBinary(const std::string& binary, const std::string& args, const std::string& env = "",
                           const std::string& redirect = "2>&1") {
  CliResult r;
  const std::string cmd = env + " " + binary + " " + args + " " + redirect;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.signaled = WIFSIGNALED(status);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// runBinary on GP_CLI, the gltf-preview the test is built for.
inline CliResult runCli(const std::string& args, const std::string& env = "", const std::string& redirect = "2>&1") {
  return runBinary(GP_CLI, args, env, redirect);
}

}  // namespace gp::test
