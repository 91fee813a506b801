// Headless backends: the one asked for is the one that renders; one asked for by name that
// cannot start exits 3 with no silent fallback; auto falls back from OSMesa to EGL.
#include <gtest/gtest.h>

#include <filesystem>

#include "run_cli.h"

namespace {

using Result = gp::test::CliResult;

Result run(const std::string& env, const std::string& args) {
  const std::string out = (std::filesystem::path(GP_BINARY_DIR) / "backend-test.png").string();
  return gp::test::runCli(std::string("render ") + GP_SOURCE_DIR + "/samples/worksheet/worksheet.gltf --size 32 -o " +
                              out + " --timings " + args,
                          env);
}

TEST(Backend, EachBackendRendersAndSaysSo) {
  for (const char* b : {"osmesa", "egl"}) {
    const Result r = run("", std::string("--backend ") + b);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find(std::string("{\"backend\": \"") + b + "\""), std::string::npos) << r.output;
  }
}

TEST(Backend, NamedBackendThatCannotStartExits3) {
  Result r = run("GP_EGL_LIBRARY=/nonexistent/libEGL.so.1", "--backend egl");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("EGL: libEGL.so.1 is not installed"), std::string::npos) << r.output;
  r = run("GP_OSMESA_LIBRARY=/nonexistent/libOSMesa.so.8", "--backend osmesa");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("OSMesa: libOSMesa is not installed"), std::string::npos) << r.output;
}

TEST(Backend, AutoFallsBackToEglWithoutOsmesa) {
  const Result r = run("GP_OSMESA_LIBRARY=/nonexistent/libOSMesa.so.8", "--backend auto");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("{\"backend\": \"egl\""), std::string::npos) << r.output;
}

// The first file loads while the context is made (main.cpp loadWithContext); what is said is
// still the load's error first, then the context's, as when one came after the other.
TEST(Backend, TheFilesErrorComesBeforeTheContexts) {
  const std::string out = (std::filesystem::path(GP_BINARY_DIR) / "backend-order-test.png").string();
  const std::string bad = std::string(GP_SOURCE_DIR) + "/tests/data/hostile/accessor_count_overflow.gltf";
  Result r = gp::test::runCli("render " + bad + " -o " + out + " --backend egl", "GP_EGL_LIBRARY=/nonexistent/libEGL.so.1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.find("EGL"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("accessor_count_overflow.gltf"), std::string::npos) << r.output;
  // A good file with the backend missing: the context's error, exit 3, named by the file.
  r = run("GP_EGL_LIBRARY=/nonexistent/libEGL.so.1", "--backend egl");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("worksheet.gltf: EGL: libEGL.so.1 is not installed"), std::string::npos) << r.output;
}

}  // namespace
