// Test support: runs the gltf-preview binary (GP_CLI) through the shell and captures its
// exit code and its stdout and stderr together.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace gp::test {

struct CliResult {
  int code = -1;       // exit status, or 128 + the signal that ended it
  std::string output;  // stdout and stderr together
};

// `env` is prepended as shell variable assignments (e.g. "GP_EGL_LIBRARY=/x").
inline CliResult runCli(const std::string& args, const std::string& env = "") {
  CliResult r;
  const std::string cmd = env + " " + std::string(GP_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace gp::test
