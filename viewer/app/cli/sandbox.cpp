#include "cli/sandbox.h"

#include <fcntl.h>
#include <linux/landlock.h>
#include <linux/seccomp.h>
#include <seccomp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "exit_codes.h"

#ifdef GP_TEST_HOOKS
#include <netinet/in.h>
#include <sys/ptrace.h>
#include <sys/uio.h>

#include <thread>
#endif

// Linux 6.1 headers (Debian 12) stop at ABI 2; later rights are defined by their ABI.
#ifndef LANDLOCK_ACCESS_FS_REFER
#define LANDLOCK_ACCESS_FS_REFER (1ULL << 13)
#endif
#ifndef LANDLOCK_ACCESS_FS_TRUNCATE
#define LANDLOCK_ACCESS_FS_TRUNCATE (1ULL << 14)
#endif

namespace gp {
namespace fs = std::filesystem;

namespace {

// The calls the denylist refuses, with the name the supervisor prints.
struct Denied {
  int nr;
  const char* name;
};
// Filled before the filter is loaded; read by the SIGSYS handler.
Denied g_denied[16];
int g_denied_count = 0;
int g_report_fd = -1;

std::string errnoText(const char* call) { return std::string(call) + ": " + std::strerror(errno); }

long landlockCreateRuleset(const landlock_ruleset_attr* attr, size_t size, uint32_t flags) {
  return syscall(SYS_landlock_create_ruleset, attr, size, flags);
}

// Async-signal-safe: write(2) and _exit(2) only.
void onSigsys(int, siginfo_t* info, void*) {
  const char* name = "unknown call";
  for (int i = 0; i < g_denied_count; ++i)
    if (g_denied[i].nr == info->si_syscall) name = g_denied[i].name;
  const int fd = g_report_fd >= 0 ? g_report_fd : 2;
  if (g_report_fd < 0) {
    const char prefix[] = "gltf-preview: sandbox violation: ";
    if (write(fd, prefix, sizeof prefix - 1) < 0) _exit(exit_code::kGl);
  }
  if (write(fd, name, std::strlen(name)) < 0) _exit(exit_code::kGl);
  if (g_report_fd < 0 && write(fd, "\n", 1) < 0) _exit(exit_code::kGl);
  _exit(exit_code::kGl);
}

#ifdef GP_TEST_HOOKS
// Test build only (tests/sandbox/): GP_TEST_SANDBOX_ESCAPE names what the worker tries once
// the sandbox is in place (only for inputs containing GP_TEST_MATCH when that is set). A
// refused open is reported like a denied call; whatever
// succeeds says so on stderr and the render goes on (the tests expect exit 3).
void reportRefused(const std::string& what) {
  const int fd = g_report_fd >= 0 ? g_report_fd : 2;
  if (write(fd, what.data(), what.size()) < 0) _exit(exit_code::kGl);
  _exit(exit_code::kGl);
}

std::thread* g_probe_thread = nullptr;
int g_probe_pipe[2] = {-1, -1};

void execTrue() {
  char arg0[] = "/bin/true";
  char* argv[] = {arg0, nullptr};
  execv("/bin/true", argv);
}

// Before the sandbox: a thread that exists already, as llvmpipe's do.
const char* escapeFor(const std::string& input) {
  const char* match = std::getenv("GP_TEST_MATCH");
  if (match && *match && input.find(match) == std::string::npos) return nullptr;
  return std::getenv("GP_TEST_SANDBOX_ESCAPE");
}

void testHookBefore(const std::string& input) {
  const char* what = escapeFor(input);
  if (!what || (std::strcmp(what, "exec-thread") != 0 && std::strcmp(what, "read-thread") != 0)) return;
  if (pipe(g_probe_pipe) != 0) return;
  const bool exec = std::strcmp(what, "exec-thread") == 0;
  g_probe_thread = new std::thread([exec] {
    char c;
    if (read(g_probe_pipe[0], &c, 1) != 1) return;
    if (exec) {
      execTrue();
      reportRefused(std::string("execve (") + std::strerror(errno) + ")");
    }
    // GP_TEST_SANDBOX_PATH: a file outside both plans.
    const char* path = std::getenv("GP_TEST_SANDBOX_PATH");
    const int fd = open(path ? path : "/", O_RDONLY | O_CLOEXEC);
    if (fd < 0) reportRefused(std::string("open from an earlier thread (") + std::strerror(errno) + ")");
    close(fd);
    std::fprintf(stderr, "sandbox test: an earlier thread opened %s\n", path ? path : "/");
  });
}

void testHookAfter(const std::string& input) {
  const char* what = escapeFor(input);
  if (!what) return;
  const std::string w = what;
  if (w == "passwd") {
    const int fd = open("/etc/passwd", O_RDONLY | O_CLOEXEC);
    if (fd < 0) reportRefused(std::string("open /etc/passwd (") + std::strerror(errno) + ")");
    close(fd);
    std::fprintf(stderr, "sandbox test: /etc/passwd was opened\n");
  } else if (w == "tcp" || w == "unix") {
    const int s = socket(w == "tcp" ? AF_INET : AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (s < 0) reportRefused(std::string("socket (") + std::strerror(errno) + ")");
    if (w == "tcp") {
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(9);
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      const int r = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
      std::fprintf(stderr, "sandbox test: a TCP socket was made (connect: %s)\n", r == 0 ? "connected" : std::strerror(errno));
    } else {
      std::fprintf(stderr, "sandbox test: an AF_UNIX socket was made\n");
    }
    close(s);
  } else if (w == "exec") {
    execTrue();
    reportRefused(std::string("execve (") + std::strerror(errno) + ")");
  } else if ((w == "exec-thread" || w == "read-thread") && g_probe_thread) {
    if (write(g_probe_pipe[1], "x", 1) == 1) g_probe_thread->join();
  } else if (w == "ptrace") {
    const long r = ptrace(PTRACE_TRACEME, 0, nullptr, nullptr);
    std::fprintf(stderr, "sandbox test: ptrace returned %ld\n", r);
  } else if (w == "process_vm_readv") {
    char src[4] = "abc", dst[4];
    iovec local{dst, sizeof dst}, remote{src, sizeof src};
    const ssize_t r = process_vm_readv(getpid(), &local, 1, &remote, 1, 0);
    std::fprintf(stderr, "sandbox test: process_vm_readv returned %zd\n", r);
  }
}
#else
void testHookBefore(const std::string&) {}
void testHookAfter(const std::string&) {}
#endif

// The Landlock rights of each ABI that the worker gives up, except what it keeps by rule.
// Device ioctls (ABI 5) are not handled: a GPU driver keeps using its open device.
uint64_t handledAccess(int abi) {
  uint64_t a = (LANDLOCK_ACCESS_FS_MAKE_SYM << 1) - 1;  // ABI 1: execute .. make_sym
  if (abi >= 2) a |= LANDLOCK_ACCESS_FS_REFER;
  if (abi >= 3) a |= LANDLOCK_ACCESS_FS_TRUNCATE;
  return a;
}

bool addPathRule(int ruleset, const std::string& path, uint64_t file_access, uint64_t dir_access, uint64_t handled,
                 std::string* err) {
  const int fd = open(path.c_str(), O_PATH | O_CLOEXEC);
  if (fd < 0) return true;  // nothing there to allow
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    *err = errnoText(("Landlock: fstat " + path).c_str());
    close(fd);
    return false;
  }
  landlock_path_beneath_attr rule{};
  rule.allowed_access = (S_ISDIR(st.st_mode) ? dir_access : file_access) & handled;
  rule.parent_fd = fd;
  const long r = syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &rule, 0);
  close(fd);
  if (r != 0) {
    *err = errnoText(("landlock_add_rule " + path).c_str());
    return false;
  }
  return true;
}

// A sanitizer build writes its reports to the folder of log_path in ASAN_OPTIONS and
// UBSAN_OPTIONS (tests/run_sanitized.sh): its workers may write there too.
std::vector<std::string> sanitizerLogDirs() {
  std::vector<std::string> dirs;
#ifdef GP_SANITIZE_BUILD
  for (const char* var : {"ASAN_OPTIONS", "UBSAN_OPTIONS", "LSAN_OPTIONS"}) {
    const char* v = std::getenv(var);
    if (!v) continue;
    const std::string opts = v;
    const auto at = opts.find("log_path=");
    if (at == std::string::npos) continue;
    const std::string path = opts.substr(at + 9, opts.find(':', at) - at - 9);
    if (!path.empty() && path[0] == '/') dirs.push_back(fs::path(path).parent_path().string());
  }
#endif
  return dirs;
}

bool applyLandlock(const SandboxPlan& plan, int abi, std::string* err) {
  const uint64_t handled = handledAccess(abi);
  constexpr uint64_t kReadFile = LANDLOCK_ACCESS_FS_READ_FILE;
  constexpr uint64_t kReadDir = LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR;
  const uint64_t kWriteFile = LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_WRITE_FILE | LANDLOCK_ACCESS_FS_TRUNCATE;
  const uint64_t kWriteDir = kWriteFile | LANDLOCK_ACCESS_FS_READ_DIR | LANDLOCK_ACCESS_FS_REMOVE_DIR |
                             LANDLOCK_ACCESS_FS_REMOVE_FILE | LANDLOCK_ACCESS_FS_MAKE_DIR |
                             LANDLOCK_ACCESS_FS_MAKE_REG | LANDLOCK_ACCESS_FS_REFER;
  // The output files exist before the rules are made: a rule names an inode.
  for (const std::string& w : plan.write) {
    std::error_code ec;
    const fs::path parent = fs::path(w).parent_path();
    if (!parent.empty()) fs::create_directories(parent, ec);
    const int fd = open(w.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;  // left to the render, which reports the unwritable output (exit 7)
    close(fd);
  }
  landlock_ruleset_attr attr{};
  attr.handled_access_fs = handled;
  const int ruleset = int(landlockCreateRuleset(&attr, sizeof attr, 0));
  if (ruleset < 0) {
    *err = errnoText("landlock_create_ruleset");
    return false;
  }
  bool ok = true;
  for (const std::string& r : plan.read) ok = ok && addPathRule(ruleset, r, kReadFile, kReadDir, handled, err);
  for (const std::string& w : plan.write) ok = ok && addPathRule(ruleset, w, kWriteFile, 0, handled, err);
  for (const std::string& w : plan.write_dirs) ok = ok && addPathRule(ruleset, w, kWriteFile, kWriteDir, handled, err);
  for (const std::string& w : sanitizerLogDirs()) ok = ok && addPathRule(ruleset, w, kWriteFile, kWriteDir, handled, err);
  if (ok && syscall(SYS_landlock_restrict_self, ruleset, 0) != 0) {
    *err = errnoText("landlock_restrict_self");
    ok = false;
  }
  close(ruleset);
  return ok;
}

bool applySeccomp(std::string* err) {
  // Denylist: every call stays allowed (llvmpipe's mmap, futex, clone, ...) except these.
  g_denied_count = 0;
  auto deny = [](int nr, const char* name) {
    if (g_denied_count < int(sizeof g_denied / sizeof g_denied[0])) g_denied[g_denied_count++] = {nr, name};
  };
  deny(SCMP_SYS(socket), "socket");
  deny(SCMP_SYS(socketpair), "socketpair");
  deny(SCMP_SYS(execve), "execve");
  deny(SCMP_SYS(execveat), "execveat");
#ifndef GP_SANITIZE_BUILD
  // LeakSanitizer stops the threads with ptrace at exit: a sanitizer build keeps it.
  deny(SCMP_SYS(ptrace), "ptrace");
#endif
  deny(SCMP_SYS(process_vm_readv), "process_vm_readv");
  deny(SCMP_SYS(process_vm_writev), "process_vm_writev");
  // io_uring can open sockets and files without the calls above.
  deny(SCMP_SYS(io_uring_setup), "io_uring_setup");
  deny(SCMP_SYS(io_uring_enter), "io_uring_enter");
  deny(SCMP_SYS(io_uring_register), "io_uring_register");

  struct sigaction sa {};
  sa.sa_sigaction = onSigsys;
  sa.sa_flags = SA_SIGINFO;
  sigemptyset(&sa.sa_mask);
  if (sigaction(SIGSYS, &sa, nullptr) != 0) {
    *err = errnoText("sigaction SIGSYS");
    return false;
  }
  scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ALLOW);
  if (!ctx) {
    *err = "seccomp_init failed";
    return false;
  }
  int rc = seccomp_attr_set(ctx, SCMP_FLTATR_CTL_TSYNC, 1);  // llvmpipe's threads too
  // A call of another architecture (int 0x80, x32) ends the process.
  if (rc == 0) rc = seccomp_attr_set(ctx, SCMP_FLTATR_ACT_BADARCH, SCMP_ACT_KILL_PROCESS);
  for (int i = 0; rc == 0 && i < g_denied_count; ++i) {
    const int nr = g_denied[i].nr;
    if (nr == SCMP_SYS(socket) || nr == SCMP_SYS(socketpair))
      rc = seccomp_rule_add(ctx, SCMP_ACT_TRAP, nr, 1, SCMP_A0(SCMP_CMP_NE, AF_UNIX));
    else
      rc = seccomp_rule_add(ctx, SCMP_ACT_TRAP, nr, 0);
    if (rc != 0) *err = std::string("seccomp_rule_add ") + g_denied[i].name + ": " + std::strerror(-rc);
  }
  if (rc == 0) {
    rc = seccomp_load(ctx);
    if (rc != 0) *err = std::string("seccomp_load: ") + std::strerror(-rc);
  } else if (err->empty()) {
    *err = std::string("seccomp_attr_set: ") + std::strerror(-rc);
  }
  seccomp_release(ctx);
  return rc == 0;
}

}  // namespace

std::string SandboxSupport::missing() const {
  std::string m;
  if (landlock_abi <= 0) m = "no Landlock (" + landlock_reason + ")";
  if (!seccomp) m += (m.empty() ? "" : " and ") + std::string("no seccomp filter (") + seccomp_reason + ")";
  return m;
}

SandboxSupport probeSandbox() {
  SandboxSupport s;
  const long abi = landlockCreateRuleset(nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
  if (abi > 0) s.landlock_abi = int(abi);
  else s.landlock_reason = errnoText("landlock_create_ruleset");
  // SECCOMP_GET_ACTION_AVAIL needs Linux 4.14; the filter needs SECCOMP_RET_TRAP.
  uint32_t action = SECCOMP_RET_TRAP;
  if (syscall(SYS_seccomp, SECCOMP_GET_ACTION_AVAIL, 0, &action) == 0) s.seccomp = true;
  else s.seccomp_reason = errnoText("seccomp");
  return s;
}

namespace {

// Where Mesa keeps its shader cache (Mesa 22: MESA_SHADER_CACHE_DIR, else
// $XDG_CACHE_HOME/mesa_shader_cache, else ~/.cache/mesa_shader_cache).
std::string mesaShaderCache() {
  if (const char* d = std::getenv("MESA_SHADER_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/mesa_shader_cache";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/mesa_shader_cache";
  return "";
}

}  // namespace

SandboxPlan sandboxStartPlan(const SandboxPlan& work) {
  SandboxPlan p = work;
  p.read.insert(p.read.end(), {"/usr", "/lib", "/lib64", "/proc", "/sys", "/etc/ld.so.cache", "/etc/ld.so.preload",
                               "/etc/nsswitch.conf", "/etc/passwd", "/etc/group", "/etc/drirc", "/etc/glvnd"});
  if (const char* h = std::getenv("HOME"); h && *h) p.read.push_back(std::string(h) + "/.drirc");
  // /dev/dri's render nodes are opened read-write; /dev/null and friends too.
  p.write_dirs.push_back("/dev");
  // Mesa makes its cache folder when it starts; a rule needs it to exist beforehand.
  if (const std::string cache = mesaShaderCache(); !cache.empty()) {
    std::error_code ec;
    fs::create_directories(cache, ec);
    p.write_dirs.push_back(cache);
  }
  return p;
}

bool applyStartSandbox(const SandboxPlan& start, const SandboxSupport& support, std::string* err) {
  err->clear();
  if (support.landlock_abi <= 0) return true;
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) {
    *err = errnoText("prctl(PR_SET_NO_NEW_PRIVS)");
    return false;
  }
  return applyLandlock(start, support.landlock_abi, err);
}

std::vector<std::string> sandboxSystemReadPaths() {
  std::vector<std::string> p = {"/usr/lib", "/usr/lib64", "/lib", "/lib64", "/etc/ld.so.cache"};
  // The worker's own /proc entries and the CPU topology (thread counts; glibc's get_nprocs).
  p.insert(p.end(), {"/proc/self", "/proc/stat", "/sys/devices/system/cpu", "/sys/devices/system/node"});
  // The loader's places for its decoder modules (OpenImageIO, Draco, WebP: loader/module_open.h).
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const char* m : {"gltf-preview-oiio.so", "gltf-preview-draco.so", "gltf-preview-webp.so"})
      p.push_back((self.parent_path() / m).string());
    p.push_back((self.parent_path() / ".." / "lib" / "gltf-preview").string());
  }
  for (const char* var : {"GP_OIIO_MODULE", "GP_DRACO_MODULE", "GP_WEBP_MODULE"})
    if (const char* m = std::getenv(var); m && *m) p.push_back(m);
  // Mesa compiles the project's shaders after the sandbox: this thread may read its cache
  // (Mesa's own cache thread, started with the context, writes it under the start plan).
  if (const std::string cache = mesaShaderCache(); !cache.empty()) p.push_back(cache);
  return p;
}

bool applySandbox(const SandboxPlan& plan, const SandboxSupport& support, int report_fd, std::string* err) {
  err->clear();
  g_report_fd = report_fd;
  testHookBefore(plan.input);
  // Both Landlock and seccomp need no_new_privs for an unprivileged process.
  const bool any = support.landlock_abi > 0 || support.seccomp;
  if (any && prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) {
    *err = errnoText("prctl(PR_SET_NO_NEW_PRIVS)");
    return false;
  }
  if (support.landlock_abi > 0 && !applyLandlock(plan, support.landlock_abi, err)) return false;
  if (support.seccomp && !applySeccomp(err)) return false;
  testHookAfter(plan.input);
  return true;
}

}  // namespace gp
