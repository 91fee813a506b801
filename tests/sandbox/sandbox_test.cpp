// The worker's sandbox (viewer/app/cli/sandbox.cpp, docs/limits.md) through the test build of
// the command line, gltf-preview-sandbox-test (GP_CLI), whose worker tries what
// GP_TEST_SANDBOX_ESCAPE names once its sandbox is in place. gp_without_kernel_feature
// (GP_WITHOUT) runs it as if the kernel had no Landlock or no seccomp filter.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli/sandbox.h"
#include "run_cli.h"
#include "test_files.h"

namespace fs = std::filesystem;
using gp::test::runCli;
using gp::test::scratchDir;
using gp::test::sourcePath;

namespace {

const std::string kSphere = sourcePath("tests/data/builtin/sphere.gltf");

// The desktop's form: thumbnail -s SIZE INPUT OUTPUT, with the worker trying `escape`.
gp::test::CliResult thumbnail(const fs::path& out, const std::string& escape, const std::string& extra = "") {
  return runCli("thumbnail -s 32 " + extra + " " + kSphere + " " + out.string(),
                escape.empty() ? "" : "GP_TEST_SANDBOX_ESCAPE=" + escape);
}

bool landlockHere() { return gp::probeSandbox().landlock_abi > 0; }

}  // namespace

// This kernel's support decides what auto gives; the tests below state which they need.
TEST(Sandbox, KernelSupportIsProbed) {
  const gp::SandboxSupport s = gp::probeSandbox();
  EXPECT_TRUE(s.seccomp) << s.seccomp_reason;
  EXPECT_EQ(s.complete(), s.landlock_abi > 0 && s.seccomp);
  if (!s.complete()) {
    EXPECT_FALSE(s.missing().empty());
  }
}

TEST(Sandbox, ThumbnailWithoutEscapeWritesItsPicture) {
  const fs::path d = scratchDir("sandbox", "plain");
  const auto r = thumbnail(d / "t.png", "");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_GT(fs::file_size(d / "t.png"), 0u);
}

TEST(Sandbox, ReadingOutsideTheAssetFolderIsRefused) {
  const fs::path d = scratchDir("sandbox", "passwd");
  const auto r = thumbnail(d / "t.png", "passwd");
  if (!landlockHere()) {
    // Without Landlock only seccomp is in place: the open succeeds, as docs/limits.md says.
    EXPECT_NE(r.output.find("/etc/passwd was opened"), std::string::npos) << r.output;
    return;
  }
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, kSphere + ": sandbox violation: open /etc/passwd (Permission denied)\n");
  // The output the worker made empty before its sandbox does not stay behind.
  EXPECT_FALSE(fs::exists(d / "t.png"));
}

// A forbidden system call ends the worker with exit 3 and one line naming it, and leaves no
// output. The filter covers the threads that existed before it (llvmpipe's):
// SCMP_FLTATR_CTL_TSYNC, hence exec-thread.
struct Violation {
  const char* hook;  // GP_TEST_SANDBOX_ESCAPE
  const char* syscall;  // what the line names
};

class SandboxViolation : public ::testing::TestWithParam<Violation> {};

TEST_P(SandboxViolation, EndsTheWorker) {
  const Violation v = GetParam();
  const fs::path d = scratchDir("sandbox", std::string("violation_") + v.hook);
  const auto r = thumbnail(d / "t.png", v.hook);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, kSphere + ": sandbox violation: " + v.syscall + "\n");
  EXPECT_FALSE(fs::exists(d / "t.png"));
}

INSTANTIATE_TEST_SUITE_P(Sandbox, SandboxViolation,
                         ::testing::Values(Violation{"tcp", "socket"}, Violation{"exec", "execve"},
                                           Violation{"exec-thread", "execve"},
                                           Violation{"process_vm_readv", "process_vm_readv"}),
                         [](const ::testing::TestParamInfo<Violation>& info) {
                           std::string n = info.param.hook;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(Sandbox, UnixSocketStaysAllowed) {
  const fs::path d = scratchDir("sandbox", "unix");
  const auto r = thumbnail(d / "t.png", "unix");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, "sandbox test: an AF_UNIX socket was made\n");
  EXPECT_GT(fs::file_size(d / "t.png"), 0u);
}

// Landlock binds the threads a thread starts after it restricts itself: the start stage,
// taken before the GL context, holds the threads Mesa starts to the start plan.
TEST(Sandbox, AnEarlierThreadCannotReadOutsideTheStartPlan) {
  const fs::path d = scratchDir("sandbox", "read_thread");
  { std::ofstream(d / "secret.txt") << "secret"; }
  const auto r = runCli("thumbnail -s 32 " + kSphere + " " + (d / "t.png").string(),
                        "GP_TEST_SANDBOX_ESCAPE=read-thread GP_TEST_SANDBOX_PATH=" + (d / "secret.txt").string());
  if (!landlockHere()) {
    EXPECT_NE(r.output.find("an earlier thread opened"), std::string::npos) << r.output;
    return;
  }
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, kSphere + ": sandbox violation: open from an earlier thread (Permission denied)\n");
}

TEST(Sandbox, PtraceEndsTheWorker) {
  const fs::path d = scratchDir("sandbox", "ptrace");
  const auto r = thumbnail(d / "t.png", "ptrace");
#ifdef GP_SANITIZE_BUILD
  // A sanitizer build keeps ptrace for LeakSanitizer (viewer/app/cli/sandbox.cpp).
  EXPECT_EQ(r.code, 0) << r.output;
#else
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, kSphere + ": sandbox violation: ptrace\n");
#endif
}

// The same attempts succeed with the sandbox off: the hooks do what they say.
TEST(Sandbox, OffLeavesTheWorkerFree) {
  const fs::path d = scratchDir("sandbox", "off");
  auto r = runCli("render " + kSphere + " --size 16 --timeout 60 --sandbox off -o " + (d / "a.png").string(),
                  "GP_TEST_SANDBOX_ESCAPE=passwd");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, "sandbox test: /etc/passwd was opened\n");
  r = runCli("render " + kSphere + " --size 16 --timeout 60 --sandbox off -o " + (d / "b.png").string(),
             "GP_TEST_SANDBOX_ESCAPE=tcp");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("sandbox test: a TCP socket was made"), std::string::npos) << r.output;
}

// render --sandbox on without --timeout parses each file in a sandboxed worker too, and a
// batch goes on past the file whose worker broke its sandbox.
TEST(Sandbox, OnWithoutTimeoutUsesAWorkerPerFile) {
  const fs::path d = scratchDir("sandbox", "on_batch");
  const std::string other = sourcePath("samples/worksheet/worksheet.gltf");
  const auto r = runCli("render " + kSphere + " " + other + " --size 16 --sandbox on -q --out-dir " + d.string(),
                        "GP_TEST_MATCH=sphere GP_TEST_SANDBOX_ESCAPE=exec");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, kSphere + ": sandbox violation: execve\n");
  EXPECT_FALSE(fs::exists(d / "sphere.png"));
  EXPECT_GT(fs::file_size(d / "worksheet.png"), 0u);
}

// Inside the sandbox the worker still writes what --reference writes on a mismatch.
TEST(Sandbox, ReferenceMismatchWritesActualAndDiff) {
  const fs::path d = scratchDir("sandbox", "reference");
  const std::string ref = (d / "red.png").string();
  auto r = runCli("render " + kSphere + " --size 32 --part 1 --background '#ff0000' --sandbox off -o " + ref);
  ASSERT_EQ(r.code, 0) << r.output;
  r = runCli("render " + kSphere + " --size 32 --sandbox on -q --reference " + ref + " -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_GT(fs::file_size(d / "a.actual.png"), 0u);
  EXPECT_GT(fs::file_size(d / "a.diff.png"), 0u);
  // A match leaves no empty .actual/.diff files behind.
  r = runCli("render " + kSphere + " --size 32 --sandbox on -q --reference " + (d / "a.png").string() + " -o " +
             (d / "b.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(d / "b.actual.png"));
  EXPECT_FALSE(fs::exists(d / "b.diff.png"));
}

TEST(Sandbox, FailedRenderLeavesNoEmptyOutput) {
  const fs::path d = scratchDir("sandbox", "failed");
  const auto r = runCli("render " + d.string() + "/missing.gltf --sandbox on -q -o " + (d / "m.png").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(d / "m.png"));
}

TEST(Sandbox, UsageErrors) {
  const fs::path d = scratchDir("sandbox", "usage");
  auto r = runCli("render " + kSphere + " --sandbox maybe -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output, "gltf-preview: --sandbox needs auto, on or off (see --help)\n");
  r = thumbnail(d / "t.png", "", "--sandbox off");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output, "gltf-preview: thumbnail always sandboxes where the kernel can (--sandbox is for render)\n");
}

// --camera all names its outputs only after the scene is read: on refuses, auto leaves
// Landlock out with one warning and keeps the seccomp filter.
TEST(Sandbox, CameraAllHasNoLandlock) {
  const fs::path d = scratchDir("sandbox", "camera_all");
  auto r = runCli("render " + kSphere + " --camera all --size 16 --sandbox on -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, kSphere +
                          ": --sandbox on: --camera all writes a file per camera, which the sandbox cannot "
                          "name before the scene is read (use --sandbox auto or off)\n");
  r = runCli("render " + kSphere + " --camera all --size 16 --timeout 60 -o " + (d / "a.png").string(),
             "GP_TEST_SANDBOX_ESCAPE=exec");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("warning: the sandbox is incomplete here: no Landlock (--camera all names its outputs "
                          "after the scene is read)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(kSphere + ": sandbox violation: execve\n"), std::string::npos) << r.output;
}

// A kernel without Landlock: on refuses (exit 3), auto warns once per command and keeps the
// seccomp filter.
TEST(Sandbox, WithoutLandlock) {
  const fs::path d = scratchDir("sandbox", "no_landlock");
  const std::string without = std::string(GP_WITHOUT) + " landlock";
  // runCli puts `env` before GP_CLI: the helper runs GP_CLI with the variables set before it.
  const auto run = [&](const std::string& args, const std::string& env = "") {
    return runCli(args, env + " " + without);
  };
  auto r = run("render " + kSphere + " --size 16 --sandbox on -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output,
            kSphere + ": --sandbox on: no Landlock (landlock_create_ruleset: Function not implemented)\n");
  EXPECT_FALSE(fs::exists(d / "a.png"));
  r = run("render " + kSphere + " " + kSphere + " --size 16 --timeout 60 --out-dir " + d.string(),
          "GP_TEST_SANDBOX_ESCAPE=passwd");
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string warning =
      "warning: the sandbox is incomplete here: no Landlock (landlock_create_ruleset: Function not implemented); "
      "workers run with what is left (--sandbox off to silence)\n";
  EXPECT_EQ(r.output.find(warning), 0u) << r.output;
  EXPECT_EQ(r.output.find(warning, 1), std::string::npos) << "one warning line per command: " << r.output;
  EXPECT_NE(r.output.find("/etc/passwd was opened"), std::string::npos) << r.output;
  r = run("thumbnail -s 16 " + kSphere + " " + (d / "t.png").string(), "GP_TEST_SANDBOX_ESCAPE=exec");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, warning + kSphere + ": sandbox violation: execve\n");
}

TEST(Sandbox, WithoutSeccomp) {
  const fs::path d = scratchDir("sandbox", "no_seccomp");
  const std::string without = std::string(GP_WITHOUT) + " seccomp";
  auto r = runCli("render " + kSphere + " --size 16 --sandbox on -o " + (d / "a.png").string(), without);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output, kSphere + ": --sandbox on: no seccomp filter (seccomp: Function not implemented)\n");
  r = runCli("thumbnail -s 16 " + kSphere + " " + (d / "t.png").string(), "GP_TEST_SANDBOX_ESCAPE=tcp " + without);
  const std::string warning =
      "warning: the sandbox is incomplete here: no seccomp filter (seccomp: Function not implemented); "
      "workers run with what is left (--sandbox off to silence)\n";
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find(warning), 0u) << r.output;
  if (landlockHere()) {
    r = runCli("thumbnail -s 16 " + kSphere + " " + (d / "t.png").string(),
               "GP_TEST_SANDBOX_ESCAPE=passwd " + without);
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_EQ(r.output, warning + kSphere + ": sandbox violation: open /etc/passwd (Permission denied)\n");
  }
}

// thumbnail without --timeout has a deadline of its own (7 s); --timeout changes it.
TEST(Sandbox, ThumbnailHasADefaultDeadline) {
  const fs::path d = scratchDir("sandbox", "deadline");
  auto r = runCli("thumbnail -s 16 " + kSphere + " " + (d / "t.png").string(), "GP_TEST_STALL_MS=600000");
  EXPECT_EQ(r.code, 6) << r.output;
  EXPECT_EQ(r.output, kSphere + ": the render took longer than --timeout 7 s and was stopped\n");
  r = runCli("thumbnail -s 16 --timeout 0.5 " + kSphere + " " + (d / "t.png").string(), "GP_TEST_STALL_MS=600000");
  EXPECT_EQ(r.code, 6) << r.output;
  EXPECT_EQ(r.output, kSphere + ": the render took longer than --timeout 0.5 s and was stopped\n");
  EXPECT_FALSE(fs::exists(d / "t.png"));
}

// The shipped binary has no escape hook: the variable does nothing there.
TEST(Sandbox, ShippedBinaryHasNoHook) {
  EXPECT_EQ(gp::test::fileBytes(GP_SHIPPED_CLI).find("GP_TEST_SANDBOX_ESCAPE"), std::string::npos);
  EXPECT_NE(gp::test::fileBytes(GP_CLI).find("GP_TEST_SANDBOX_ESCAPE"), std::string::npos);
  const fs::path d = scratchDir("sandbox", "shipped");
  const std::string cmd = std::string("GP_TEST_SANDBOX_ESCAPE=exec ") + GP_SHIPPED_CLI + " thumbnail -s 16 " + kSphere +
                          " " + (d / "t.png").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_GT(fs::file_size(d / "t.png"), 0u);
}
