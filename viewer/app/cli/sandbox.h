// The sandbox of a worker process that parses and decodes untrusted files (docs/limits.md):
// Landlock (what it may read and write) and a seccomp-bpf denylist (no network socket, no
// execve, no ptrace, no process_vm_*, no io_uring), applied after the GL context exists and
// before the glTF file is opened. A denied call ends the worker with exit 3 after it wrote
// the call's name to the supervisor's report pipe (viewer/app/cli/supervisor.h).
#pragma once

#include <string>
#include <vector>

namespace gp {

enum class SandboxMode { Auto,
                         On,
                         Off };

// What the running kernel offers. landlock_abi 0: no Landlock (the reason says why).
struct SandboxSupport {
  int landlock_abi = 0;
  bool seccomp = false;
  std::string landlock_reason;  // "" when available
  std::string seccomp_reason;  // "" when available
  bool complete() const { return landlock_abi > 0 && seccomp; }
  // What is missing, for the warning of --sandbox auto or the refusal of --sandbox on.
  std::string missing() const;
};

SandboxSupport probeSandbox();

struct SandboxPlan {
  // Files or folders the worker may read (a folder with everything beneath it). Paths that
  // do not exist are left out.
  std::vector<std::string> read;
  // Files the worker may write: created empty now where missing (their folders too), then
  // writable (and readable) only themselves.
  std::vector<std::string> write;
  // Folders the worker may create, write and remove files and folders in (Mesa's shader
  // cache, in the start plan only).
  std::vector<std::string> write_dirs;
  // The file this worker is for (the test build's GP_TEST_MATCH picks workers by it).
  std::string input;
};

// The first of the two Landlock stages, taken in a fresh worker before the GL context: while
// it has one thread, so that every thread Mesa starts (llvmpipe's, its shader-cache writer)
// is held to it; Landlock binds the calling thread and the threads it starts later only.
// It adds to `work` (the plan of applySandbox) what creating a context reads: the system's
// libraries and configuration, /proc, /sys and /dev, ~/.drirc, and Mesa's shader cache,
// which may be written. Nothing is applied without Landlock.
SandboxPlan sandboxStartPlan(const SandboxPlan& work);
bool applyStartSandbox(const SandboxPlan& start, const SandboxSupport& support, std::string* err);

// Restricts this process with what `support` offers: Landlock by `plan` where
// support.landlock_abi > 0, seccomp for every thread where support.seccomp. A denied call
// writes its name to `report_fd` (stderr when -1) and ends the process with exit 3.
// With neither (--sandbox off) it changes nothing. False + `err` when the kernel refused a
// step it claims to support.
bool applySandbox(const SandboxPlan& plan, const SandboxSupport& support, int report_fd, std::string* err);

// The system folders a worker may read after the sandbox: the shared libraries that a late
// dlopen maps (the OpenImageIO module beside the executable, or in ../lib/gltf-preview, and
// its dependencies), and the Mesa shader cache.
std::vector<std::string> sandboxSystemReadPaths();

}  // namespace gp
