// Every glTF 2 file of Debian's assimp-testmodels through `gltf-preview render`: a broken
// file renders or fails cleanly (exit 2 or 5 with a message naming the file), never by
// a signal or a hang; a valid model renders, or is refused as unsupported (exit 5) with
// a message naming the feature. Expected outcomes are pinned per file below.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <vector>

#include "image/image.h"
#include "run_cli.h"

namespace fs = std::filesystem;

namespace {

struct Expect {
  int code;
  const char* message;  // a part of the message ("" for a clean render)
};

// Valid models the tool refuses, and why.
const std::map<std::string, Expect> kRefused = {
    // Required extensions the renderer does not implement.
    {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf",
     {5, "extensionsRequired: required extension KHR_technique_webgl is not supported"}},
    // Points and lines only (modes 0-3): the tool draws triangles.
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", {5, "points and lines"}},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf", {5, "points and lines"}},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", {5, "points and lines"}},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_03.gltf", {5, "points and lines"}},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf", {5, "points and lines"}},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf", {5, "points and lines"}},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", {5, "points and lines"}},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", {5, "points and lines"}},
};

// The broken files (assimp's own tests for bad input) and how each ends here.
const std::map<std::string, Expect> kBroken = {
    {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", {2, "accessors[2]: POSITION has a non-finite value"}},
    {"IncorrectVertexArrays/Cube.gltf", {2, "bufferViews[2].byteLength: bufferView (offset 504, length 432) does not fit"}},
    {"IndexOutOfRange/AllIndicesOutOfRange.gltf", {2, "accessors[0]: index 65535 at position 0 is not below the vertex count 24"}},
    {"IndexOutOfRange/IndexOutOfRange.gltf", {2, "accessors[0]: index 255 at position 0 is not below the vertex count 24"}},
    {"MissingBin/BoxTextured.gltf", {2, "buffers[0].uri: cannot read buffer file 'BoxTextured0.bin': it names no existing file"}},
    {"RecursiveNodes/RecursiveNodes.gltf", {2, "nodes[0]: node is its own ancestor (a cycle in the node graph)"}},
    // Its bin is not beside it in the package; the wrong-typed scene is then moot.
    {"SchemaFailures/sceneWrongType.gltf", {2, "buffers[0].uri: cannot read buffer file 'BoxTextured0.bin'"}},
    {"TestNoRootNode/NoScene.gltf", {2, "scene: scene index 0 is out of range (the file has 0)"}},
    {"TestNoRootNode/SceneWithoutNodes.gltf", {2, "scenes: the scene has no mesh to render"}},
    {"wrongTypes/badArray.gltf", {2, "scenes: the scene has no mesh to render"}},
    // tinygltf skips the wrongly typed values; what is left renders.
    {"wrongTypes/badExtension.gltf", {0, ""}},
    {"wrongTypes/badNumber.gltf", {0, ""}},
    {"wrongTypes/badObject.gltf", {0, ""}},
    {"wrongTypes/badString.gltf", {0, ""}},
    {"wrongTypes/badUint.gltf", {0, ""}},
    {"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", {0, ""}},
    {"issue_3269/texcoord_crash.gltf", {0, ""}},
};

using Result = gp::test::CliResult;
Result run(const std::string& args) { return gp::test::runCli(args); }

TEST(AssimpCorpus, EveryModelRendersOrFailsCleanly) {
  const fs::path root = GP_ASSIMP_MODELS;
  if (!fs::is_directory(root))
    GTEST_SKIP() << root << " is absent: install the Debian package assimp-testmodels to run this test";
  const fs::path out = fs::path(GP_BINARY_DIR) / "assimp-out";
  fs::create_directories(out);
  std::set<std::string> seen;
  int rendered = 0, refused = 0, failed = 0;
  std::vector<std::string> refusals;  // the messages of the models refused as unsupported
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    const std::string rel = fs::relative(e.path(), root).string();
    SCOPED_TRACE(rel);
    seen.insert(rel);
    // The supervisor bounds each file: a hang is exit 6, a crash exit 3, both failures here.
    // --background none: the covered pixels (alpha > 0) show that geometry was drawn.
    const fs::path png = out / (std::to_string(seen.size()) + ".png");
    const Result r = run("render '" + e.path().string() + "' --size 64 --background none --timeout 120 -o '" +
                         png.string() + "'");
    EXPECT_FALSE(r.signaled) << r.output;
    auto it = kRefused.find(rel);
    const bool broken = kBroken.count(rel) > 0;
    const Expect expect = it != kRefused.end() ? it->second : broken ? kBroken.at(rel)
                                                                     : Expect{0, ""};
    EXPECT_EQ(r.code, expect.code) << r.output;
    if (expect.code != 0) {
      // One line naming the file, then the glTF path and what is wrong.
      EXPECT_EQ(r.output.rfind(e.path().string() + ": ", 0), 0u) << r.output;
      EXPECT_NE(r.output.find(expect.message), std::string::npos) << r.output;
    }
    if (r.code == 0) {
      gp::Image img;
      std::string err;
      if (!gp::readImageFile(png.string(), &img, &err)) {
        ADD_FAILURE() << err;
      } else {
        size_t covered = 0;
        for (size_t i = 3; i < img.pixels8.size(); i += 4) covered += img.pixels8[i] > 0;
        EXPECT_EQ(img.channels, 4) << png;
        EXPECT_GT(covered, 0u) << "nothing drawn: " << png;
      }
    }
    if (r.code == 0) ++rendered;
    else if (r.code == 5) ++refused, refusals.push_back(r.output.substr(0, r.output.find('\n')));
    else ++failed;
  }
  for (const auto& m : {kRefused, kBroken})
    for (const auto& [rel, expect] : m) EXPECT_TRUE(seen.count(rel)) << rel << " is listed but not installed";
  std::printf("assimp corpus: %zu files, %d rendered, %d refused as unsupported, %d failed cleanly\n", seen.size(),
              rendered, refused, failed);
  for (const auto& line : refusals) std::printf("  refused: %s\n", line.c_str());
}

}  // namespace
