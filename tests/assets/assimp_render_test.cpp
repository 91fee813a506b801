// The glTF 2.0 models of the Debian package assimp-testmodels, through the command line: each
// valid model renders with --background none to an image with covered pixels (alpha > 0:
// geometry was drawn), and each refused one exits with the expected code and names its
// reason. The refused list is written to {build}/assets-out/assimp_refused.txt.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "image.h"

namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = "/usr/share/assimp/models/glTF2";

struct Expectation {
  const char* file;    // relative to kCorpus
  int code;            // exit code of render
  const char* reason;  // for a refusal: a part of the message on stderr
};

// Every glTF 2.0 file the package installs. A new file fails AllModelsAreListed.
const Expectation kModels[] = {
    {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 0, ""},
    {"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", 0, ""},
    {"BoxTexcoords-glTF/boxTexcoords.gltf", 0, ""},
    {"BoxTextured-glTF/BoxTextured.gltf", 0, ""},
    {"BoxTextured-glTF-Binary/BoxTextured.glb", 0, ""},
    {"BoxTextured-glTF-Embedded/BoxTextured.gltf", 0, ""},
    {"BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", 0, ""},
    {"ClearCoat-glTF/ClearCoatTest.gltf", 0, ""},
    {"cameras/Cameras.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_14.gltf", 0, ""},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_15.gltf", 0, ""},
    {"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", 0, ""},
    {"issue_3269/texcoord_crash.gltf", 0, ""},
    {"simple_skin/simple_skin.gltf", 0, ""},
    {"textureTransform/TextureTransformTest.gltf", 0, ""},
    {"wrongTypes/badExtension.gltf", 0, ""},
    {"wrongTypes/badNumber.gltf", 0, ""},
    {"wrongTypes/badObject.gltf", 0, ""},
    {"wrongTypes/badString.gltf", 0, ""},
    {"wrongTypes/badUint.gltf", 0, ""},
    // Unsupported (exit 5): a required extension, or nothing but points and lines.
    {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", 5, "KHR_technique_webgl"},
    {"draco/2CylinderEngine.gltf", 5, "KHR_draco_mesh_compression"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", 5, "points"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf", 5, "points"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", 5, "lines"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_03.gltf", 5, "lines"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf", 5, "lines"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf", 5, "lines"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", 5, "lines"},
    {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", 5, "lines"},
    // Invalid input (exit 2), each with the glTF path of what is wrong.
    {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", 2, "non-finite"},
    {"IncorrectVertexArrays/Cube.gltf", 2, "does not fit"},
    {"IndexOutOfRange/AllIndicesOutOfRange.gltf", 2, "is not below the vertex count"},
    {"IndexOutOfRange/IndexOutOfRange.gltf", 2, "is not below the vertex count"},
    {"MissingBin/BoxTextured.gltf", 2, "buffers[0].uri"},
    {"RecursiveNodes/RecursiveNodes.gltf", 2, "cycle"},
    {"SchemaFailures/sceneWrongType.gltf", 2, "buffers[0].uri"},
    {"TestNoRootNode/NoScene.gltf", 2, "scene"},
    {"TestNoRootNode/SceneWithoutNodes.gltf", 2, "no mesh to render"},
    {"wrongTypes/badArray.gltf", 2, "no mesh to render"},
};

struct Result {
  int code = -1;
  std::string err;  // stderr
};

Result run(const std::string& args) {
  Result r;
  const std::string cmd = std::string(GP_CLI) + " " + args + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.err.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

fs::path outDir() {
  const fs::path d = fs::path(GP_BINARY_DIR) / "assets-out" / "assimp";
  fs::create_directories(d);
  return d;
}

std::string outName(const std::string& rel) {
  std::string s = rel;
  for (char& c : s)
    if (c == '/') c = '_';
  return s + ".png";
}

class AssimpModel : public ::testing::TestWithParam<Expectation> {};

TEST_P(AssimpModel, RendersOrIsRefusedByReason) {
  const Expectation& e = GetParam();
  const fs::path model = kCorpus / e.file;
  if (!fs::exists(model)) GTEST_SKIP() << model << " missing (package assimp-testmodels)";
  const fs::path out = outDir() / outName(e.file);
  fs::remove(out);
  const Result r = run("render '" + model.string() + "' --background none --size 96 -o '" + out.string() + "'");
  ASSERT_EQ(r.code, e.code) << r.err;
  if (e.code != 0) {
    EXPECT_NE(r.err.find(e.reason), std::string::npos) << "expected the reason '" << e.reason << "' in: " << r.err;
    EXPECT_NE(r.err.find(model.string()), std::string::npos) << "the message names the file: " << r.err;
    return;
  }
  gp::Image img;
  std::string err;
  ASSERT_TRUE(gp::readImageFile(out.string(), &img, &err)) << err;
  ASSERT_EQ(img.channels, 4);
  size_t covered = 0;
  for (size_t i = 3; i < img.pixels8.size(); i += 4) covered += img.pixels8[i] > 0;
  // Geometry was drawn: some pixels are covered, and the background stays transparent
  // somewhere unless the model fills the frame.
  EXPECT_GT(covered, 0u) << out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, AssimpModel, ::testing::ValuesIn(kModels),
                         [](const ::testing::TestParamInfo<Expectation>& info) {
                           std::string s = info.param.file;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

TEST(AssimpCorpus, AllModelsAreListedAndRefusalsReported) {
  if (!fs::exists(kCorpus)) GTEST_SKIP() << kCorpus << " missing (package assimp-testmodels)";
  std::set<std::string> listed;
  for (const auto& e : kModels) listed.insert(e.file);
  for (const auto& entry : fs::recursive_directory_iterator(kCorpus)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    const std::string rel = fs::relative(entry.path(), kCorpus).string();
    EXPECT_TRUE(listed.count(rel)) << rel << " is not in kModels: add it with its expected outcome";
  }
  std::ofstream report(outDir().parent_path() / "assimp_refused.txt");
  for (const auto& e : kModels)
    if (e.code != 0) report << e.code << "\t" << e.file << "\t" << e.reason << "\n";
}

}  // namespace
