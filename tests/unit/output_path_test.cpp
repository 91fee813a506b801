// `-o FILE` writes exactly FILE (PNG when the extension says nothing), `--reference` reads it
// back, and an output that cannot be written is exit 7 with the path and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run_cli.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace gp {
namespace {

const std::string kScene = test::sourcePath("samples/worksheet/worksheet.gltf");

TEST(OutputPath, NoExtensionWritesExactlyThePathAsPng) {
  const fs::path d = test::scratchDir("output-path", "noext");
  auto r = test::runCli("render " + kScene + " --size 48 -o " + (d / "noext").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "noext"));
  EXPECT_FALSE(fs::exists(d / "noext.png"));
  EXPECT_EQ(test::fileBytes(d / "noext").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // The same render compared with it: a match.
  r = test::runCli("render " + kScene + " --size 48 -o " + (d / "again").string() + " --reference " +
                   (d / "noext").string());
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(OutputPath, UnwritableOutputIsExit7WithTheReason) {
  auto r = test::runCli("render " + kScene + " --size 48 -o /dev/full");
  EXPECT_EQ(r.code, 7) << r.output;
  EXPECT_NE(r.output.find("/dev/full: cannot write the image (No space left on device)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists("/dev/full.png"));
  // A folder that cannot exist: its parent is a file.
  const fs::path d = test::scratchDir("output-path", "under-a-file");
  std::ofstream(d / "file") << "x";
  r = test::runCli("render " + kScene + " --size 48 -o " + (d / "file" / "a.png").string());
  EXPECT_EQ(r.code, 7) << r.output;
  EXPECT_NE(r.output.find("a.png"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gp
