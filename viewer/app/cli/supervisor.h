// Runs one render in a worker process with a deadline (--timeout). A stuck llvmpipe
// draw or image decode cannot be cancelled inside its process, and fork() after
// llvmpipe has started its threads is unsafe, so the supervisor forks before any GL
// context exists in this process and kills the worker on timeout.
#pragma once

#include <functional>
#include <string>

#include "exit_codes.h"

namespace gp {

// Exit codes of cli.md that the supervisor itself produces.
constexpr int kSupervisorCrash = exit_code::kGl;  // the worker died from a signal
constexpr int kSupervisorTimeout = exit_code::kTimeout;  // the worker ran past the deadline (killed)

// Forks a worker that runs `work` and exits with its result; waits at most
// `timeout_s` seconds (no deadline when 0), then SIGKILLs it. Returns the worker's exit
// code, or kSupervisorTimeout / kSupervisorCrash with `message` saying what happened ("" on
// a normal exit). A worker that wrote to its report pipe (supervisorReportFd) broke its
// sandbox: kSupervisorCrash with "sandbox violation: <what it wrote>". No GL context may be
// current or exist in the calling process.
int runSupervised(const std::function<int()>& work, double timeout_s, std::string* message);

// In a worker of runSupervised: the write end of its report pipe (viewer/app/cli/sandbox.h
// writes the name of a denied call there); -1 elsewhere.
int supervisorReportFd();

}  // namespace gp
