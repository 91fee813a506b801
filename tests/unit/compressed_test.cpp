// The compression extensions on the small committed files of tests/data/compressed (made by
// gltfpack, draco_transcoder and cwebp: make_compressed.sh): each decodes to the geometry or
// pixels of its uncompressed source, and each hostile change to the extension JSON is one
// line with the glTF path and the documented status, before any decoder runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

#include "loader.h"
#include "run_cli.h"

namespace fs = std::filesystem;

namespace gp {
namespace {

const std::string kDir = std::string(GP_SOURCE_DIR) + "/tests/data/compressed/";

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<unsigned char> bytesOf(const std::string& s) { return {s.begin(), s.end()}; }

// Loads a .gltf's text in memory with its .bin (and images) from the folder.
bool loadText(const std::string& name, const std::string& text, Scene* scene, LoadError* error,
              const LoadOptions& options = LoadOptions()) {
  MemoryFiles files;
  for (const auto& e : fs::directory_iterator(kDir))
    if (e.path().extension() != ".gltf") files[e.path().filename().string()] = bytesOf(readText(e.path().string()));
  return loadSceneFromMemory(name, bytesOf(text), files, options, scene, error);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The largest distance between the two scenes' world positions, vertex for vertex after
// matching each compressed vertex to its nearest source vertex (the tools reorder them).
double maxVertexOffset(const Scene& a, const Scene& b) {
  const auto& pa = a.meshes.at(0).primitives.at(0).positions;
  double worst = 0.0;
  const glm::dmat4& wa = a.instances.at(0).world;
  const glm::dmat4& wb = b.instances.at(0).world;
  for (const auto& v : b.meshes.at(0).primitives.at(0).positions) {
    const glm::dvec3 q = glm::dvec3(wb * glm::dvec4(glm::dvec3(v), 1.0));
    double best = 1e30;
    for (const auto& u : pa) best = std::min(best, glm::length(glm::dvec3(wa * glm::dvec4(glm::dvec3(u), 1.0)) - q));
    worst = std::max(worst, best);
  }
  return worst;
}

Scene loadOk(const std::string& path) {
  Scene s;
  LoadError e;
  EXPECT_TRUE(loadScene(path, LoadOptions(), &s, &e)) << e.message;
  return s;
}

TEST(Compressed, MeshoptAndDracoDecodeToTheSourceSphere) {
  const Scene source = loadOk(std::string(GP_SOURCE_DIR) + "/tests/data/builtin/sphere.gltf");
  for (const char* f : {"sphere_meshopt.glb", "sphere_meshopt.gltf", "sphere_draco.glb", "sphere_draco.gltf"}) {
    SCOPED_TRACE(f);
    const Scene s = loadOk(kDir + f);
    ASSERT_EQ(s.meshes.size(), 1u);
    // 11904 indices in the source; gltfpack and Draco keep every triangle.
    EXPECT_EQ(s.meshes[0].primitives[0].indices.size(), source.meshes[0].primitives[0].indices.size());
    // The unit sphere: gltfpack's 14-bit and Draco's 11-bit positions move a vertex by
    // at most 2 / 2^11 = 0.001 (measured: 0.0002 and 0.0006).
    EXPECT_LT(maxVertexOffset(source, s), 0.001);
    EXPECT_FALSE(s.decoded_streams.empty());
    for (const auto& d : s.decoded_streams) EXPECT_GT(d.decoded_bytes, d.compressed_bytes) << d.path;
  }
}

TEST(Compressed, InfoListsEachDecodedObject) {
  const auto r = test::runCli("info " + kDir + "sphere_meshopt.glb");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"extension\": \"EXT_meshopt_compression\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"path\": \"bufferViews[2]\""), std::string::npos) << r.output;
  const auto d = test::runCli("info " + kDir + "sphere_draco.glb");
  ASSERT_EQ(d.code, 0) << d.output;
  EXPECT_NE(d.output.find("\"compressed_bytes\": 6912"), std::string::npos) << d.output;
  EXPECT_NE(d.output.find("\"path\": \"meshes[0].primitives[0]\""), std::string::npos) << d.output;
}

// The sandboxed worker (Landlock) may read the Draco and WebP modules, as the OpenImageIO one.
TEST(Compressed, RendersInTheSandbox) {
  for (const char* f : {"sphere_draco.glb", "checker_webp.gltf", "sphere_meshopt.glb"}) {
    const auto r = test::runCli("render " + kDir + f + " --sandbox on --size 32 -o " +
                                    (fs::path(GP_BINARY_DIR) / "compressed-sandbox.png").string(),
                                "", "2>&1");
    EXPECT_EQ(r.code, 0) << f << ": " << r.output;
  }
}

TEST(Compressed, WebpIsPreferredAndDecodesToThePngPixels) {
  const Scene png = loadOk(kDir + "checker_png.gltf");
  for (const char* f : {"checker_webp.gltf", "checker_webp_only.gltf"}) {
    SCOPED_TRACE(f);
    const Scene s = loadOk(kDir + f);
    const int image = s.materials.at(0).base_color_texture.image;
    // The WebP image is the one decoded: the fallback PNG (images[0] of checker_webp) is not.
    EXPECT_EQ(image, std::string(f) == "checker_webp.gltf" ? 1 : 0);
    ASSERT_FALSE(s.images[size_t(image)].pixels8.empty());
    const Image& a = png.images[0];
    const Image& b = s.images[size_t(image)];
    ASSERT_EQ(b.width, a.width);
    ASSERT_EQ(b.height, a.height);
    for (int p = 0; p < a.width * a.height; ++p)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(b.pixels8[size_t(p * b.channels + c)], a.pixels8[size_t(p * a.channels + c)]) << p;
    EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
  }
}

TEST(Compressed, BasisuRefusedWhenRequiredAndFallsBackWithOneWarning) {
  Scene s;
  LoadError e;
  EXPECT_FALSE(loadScene(kDir + "checker_basisu_required.gltf", LoadOptions(), &s, &e));
  EXPECT_EQ(e.status, LoadStatus::Unsupported);
  EXPECT_NE(e.message.find("extensionsRequired: required extension KHR_texture_basisu is not supported (KTX2"),
            std::string::npos)
      << e.message;
  const Scene f = loadOk(kDir + "checker_basisu.gltf");
  EXPECT_EQ(f.materials.at(0).base_color_texture.image, 0);
  EXPECT_FALSE(f.images[0].pixels8.empty());
  ASSERT_EQ(f.warnings.size(), 1u) << f.warnings[1];
  EXPECT_NE(f.warnings[0].find("KHR_texture_basisu (KTX2) is not decoded"), std::string::npos) << f.warnings[0];
  const auto r = test::runCli("render " + kDir + "checker_basisu_required.gltf -o " +
                                  (fs::path(GP_BINARY_DIR) / "basisu.png").string(),
                              "", "2>&1");
  EXPECT_EQ(r.code, 5) << r.output;
}

// One hostile edit of a committed file: the text `from` replaced by `to` must be refused
// with `status` and a message holding `message`.
struct Hostile {
  std::string file, from, to;
  LoadStatus status = LoadStatus::Input;
  std::string message;
};

// The cases of tests/data/compressed/hostile_edits.json, grouped by what they check; empty
// (and the count test below fails) when it cannot be read.
std::vector<Hostile> hostileEdits() {
  std::vector<Hostile> cases;
  const nlohmann::json j = nlohmann::json::parse(readText(kDir + "hostile_edits.json"), nullptr, false);
  if (!j.is_array()) return cases;
  try {
    for (const auto& group : j)
      for (const auto& e : group.at("edits"))
        cases.push_back({group.at("file").get<std::string>(), e.at("from").get<std::string>(),
                         e.at("to").get<std::string>(),
                         e.at("status").get<std::string>() == "unsupported" ? LoadStatus::Unsupported : LoadStatus::Input,
                         e.at("message").get<std::string>()});
  } catch (const nlohmann::json::exception&) {
    cases.clear();
  }
  return cases;
}

// Names each case (in ctest too) by its file and the message it expects.
void PrintTo(const Hostile& h, std::ostream* os) { *os << h.file << ": " << h.message; }

TEST(Compressed, HostileEditsAreAllRead) { EXPECT_EQ(hostileEdits().size(), 17u); }

class CompressedHostile : public ::testing::TestWithParam<Hostile> {};

TEST_P(CompressedHostile, RefusedWithThePath) {
  const Hostile& h = GetParam();
  const std::string text = replaced(readText(kDir + h.file), h.from, h.to);
  Scene s;
  LoadError e;
  EXPECT_FALSE(loadText(h.file, text, &s, &e));
  EXPECT_EQ(e.status, h.status) << e.message;
  EXPECT_NE(e.message.find(h.message), std::string::npos) << e.message;
  EXPECT_EQ(e.message.find('\n'), std::string::npos) << e.message;
}

INSTANTIATE_TEST_SUITE_P(Cases, CompressedHostile, ::testing::ValuesIn(hostileEdits()));

TEST(Compressed, DecodedBytesCountAgainstTheLimit) {
  LoadOptions o;
  o.limits.decoded_bytes = 20000;  // the first meshopt view decodes to 15888 bytes, the second to 7944
  Scene s;
  LoadError e;
  EXPECT_FALSE(loadText("sphere_meshopt.gltf", readText(kDir + "sphere_meshopt.gltf"), &s, &e, o));
  EXPECT_NE(e.message.find("bufferViews[1].extensions.EXT_meshopt_compression: decoding it needs more than the "
                           "decoded limit of 20000 bytes"),
            std::string::npos)
      << e.message;
  o.limits.pixels = 3;  // the checker is 2x2
  o.limits.decoded_bytes = LoadLimits().decoded_bytes;
  EXPECT_FALSE(loadText("checker_webp_only.gltf", readText(kDir + "checker_webp_only.gltf"), &s, &e, o));
  EXPECT_NE(e.message.find("images[0]: image is 2x2 pixels, over the pixels limit of 3"), std::string::npos) << e.message;
}

TEST(Compressed, AFallbackBufferIsNeverRead) {
  // A fallback buffer naming a file that does not exist: never opened, so the load succeeds;
  // a plain bufferView on it is refused.
  std::string text = replaced(readText(kDir + "sphere_meshopt.gltf"), "{\"byteLength\":47640,",
                              "{\"uri\":\"no_such_file.bin\",\"byteLength\":47640,");
  Scene s;
  LoadError e;
  EXPECT_TRUE(loadText("sphere_meshopt.gltf", text, &s, &e)) << e.message;
  text = replaced(text, "\"bufferViews\":[", "\"bufferViews\":[{\"buffer\":1,\"byteLength\":4},");
  EXPECT_FALSE(loadText("sphere_meshopt.gltf", text, &s, &e));
  EXPECT_NE(e.message.find("bufferViews[0].buffer: buffers[1] is an EXT_meshopt_compression fallback buffer"),
            std::string::npos)
      << e.message;
}

std::string base64(const std::vector<unsigned char>& d) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < d.size(); i += 3) {
    const uint32_t v = uint32_t(d[i]) << 16 | (i + 1 < d.size() ? uint32_t(d[i + 1]) << 8 : 0) |
                       (i + 2 < d.size() ? uint32_t(d[i + 2]) : 0);
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += i + 1 < d.size() ? k[v >> 6 & 63] : '=';
    out += i + 2 < d.size() ? k[v & 63] : '=';
  }
  return out;
}

// The filters and the mode gltfpack 0.18 does not write for meshes: POSITION through the
// EXPONENTIAL filter, TANGENT (normalized shorts) through QUATERNION, indices in INDICES
// mode, encoded here by libmeshoptimizer's own encoders.
TEST(Compressed, MeshoptExponentialQuaternionAndIndicesModes) {
  const float pos[4][3] = {{-1.5f, -1.0f, 0.25f}, {1.5f, -1.0f, 0.25f}, {1.5f, 1.0f, -0.125f}, {-1.5f, 1.0f, 3.0f}};
  const float s = std::sqrt(0.5f);
  const float quat[4][4] = {{0, 0, 0, 1}, {s, 0, 0, s}, {0, s, 0, s}, {0.5f, 0.5f, 0.5f, 0.5f}};
  const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
  std::vector<unsigned char> pos_f(4 * 12), tan_f(4 * 8);
  meshopt_encodeFilterExp(pos_f.data(), 4, 12, 20, &pos[0][0]);
  meshopt_encodeFilterQuat(tan_f.data(), 4, 8, 16, &quat[0][0]);
  auto encodeVertices = [](const std::vector<unsigned char>& raw, size_t stride) {
    std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(raw.size() / stride, stride));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), raw.data(), raw.size() / stride, stride));
    return out;
  };
  const auto pos_c = encodeVertices(pos_f, 12), tan_c = encodeVertices(tan_f, 8);
  std::vector<unsigned char> idx_c(meshopt_encodeIndexSequenceBound(6, 4));
  idx_c.resize(meshopt_encodeIndexSequence(idx_c.data(), idx_c.size(), idx, 6));
  std::vector<unsigned char> data;
  auto append = [&](const std::vector<unsigned char>& part) {
    const size_t at = data.size();
    data.insert(data.end(), part.begin(), part.end());
    while (data.size() % 4) data.push_back(0);
    return at;
  };
  const size_t pos_at = append(pos_c), tan_at = append(tan_c), idx_at = append(idx_c);
  std::vector<unsigned char> normals(4 * 12);
  const float up[3] = {0, 0, 1};
  for (int v = 0; v < 4; ++v) std::memcpy(normals.data() + 12 * v, up, 12);
  const size_t nrm_at = append(normals);
  auto ext = [](size_t at, size_t len, int stride, int count, const char* mode, const char* filter) {
    return "{\"EXT_meshopt_compression\":{\"buffer\":0,\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":" +
           std::to_string(len) + ",\"byteStride\":" + std::to_string(stride) + ",\"count\":" + std::to_string(count) +
           ",\"mode\":\"" + mode + "\",\"filter\":\"" + filter + "\"}}";
  };
  const std::string gltf =
      "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"EXT_meshopt_compression\",\"KHR_mesh_quantization\"],"
      "\"extensionsRequired\":[\"EXT_meshopt_compression\",\"KHR_mesh_quantization\"],"
      "\"buffers\":[{\"byteLength\":" +
      std::to_string(data.size()) + ",\"uri\":\"data:application/octet-stream;base64," +
      base64(data) +
      "\"},{\"byteLength\":92,\"extensions\":{\"EXT_meshopt_compression\":{\"fallback\":true}}}],"
      "\"bufferViews\":["
      "{\"buffer\":1,\"byteOffset\":0,\"byteLength\":48,\"byteStride\":12,\"extensions\":" +
      ext(pos_at, pos_c.size(), 12, 4, "ATTRIBUTES", "EXPONENTIAL") +
      "},"
      "{\"buffer\":1,\"byteOffset\":48,\"byteLength\":32,\"byteStride\":8,\"extensions\":" +
      ext(tan_at, tan_c.size(), 8, 4, "ATTRIBUTES", "QUATERNION") +
      "},"
      "{\"buffer\":1,\"byteOffset\":80,\"byteLength\":12,\"extensions\":" +
      ext(idx_at, idx_c.size(), 2, 6, "INDICES", "NONE") +
      "},{\"buffer\":0,\"byteOffset\":" + std::to_string(nrm_at) +
      ",\"byteLength\":48}],"
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
      "{\"bufferView\":1,\"componentType\":5122,\"normalized\":true,\"count\":4,\"type\":\"VEC4\"},"
      "{\"bufferView\":2,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"},"
      "{\"bufferView\":3,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"}],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"TANGENT\":1,\"NORMAL\":3},\"indices\":2}]}],"
      "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}]}";
  Scene scene;
  LoadError e;
  ASSERT_TRUE(loadSceneFromMemory("filters.gltf", bytesOf(gltf), {}, LoadOptions(), &scene, &e)) << e.message;
  const Primitive& p = scene.meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.positions.size(), 4u);
  for (int v = 0; v < 4; ++v)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p.positions[size_t(v)][c], pos[v][c], 1e-5) << v;  // 20-bit mantissa
  EXPECT_EQ(p.indices, std::vector<uint32_t>(idx, idx + 6));
  ASSERT_EQ(p.tangents.size(), 4u);
  for (int v = 0; v < 4; ++v) {
    double dot = 0.0;
    for (int c = 0; c < 4; ++c) dot += double(p.tangents[size_t(v)][c]) * quat[v][c];
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-3) << v;  // the same rotation, to 16 bits (q or -q)
  }
}

}  // namespace
}  // namespace gp
