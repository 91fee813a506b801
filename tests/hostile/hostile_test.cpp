// Hostile and broken input (issue 6): every file of tests/data/hostile/ fails with its
// exact message and status, or loads with its exact warning; the limits, the confined
// file access and the --timeout supervisor through the command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "loader.h"
#include "run_cli.h"
#include "test_files.h"

namespace fs = std::filesystem;
using namespace gp;

namespace {

const std::string kDir = std::string(GP_SOURCE_DIR) + "/tests/data/hostile/";

struct Case {
  const char* file;
  LoadStatus status;
  const char* message;  // after "<path>: "
};

// One line per failure kind; the file is named after it (tests/hostile/make_corpus.py).
const Case kCases[] = {
    // Containers, checked before tinygltf sees the bytes.
    {"not_gltf.gltf", LoadStatus::Input, "not a glTF file (neither JSON nor GLB)"},
    {"json_too_deep.gltf", LoadStatus::Input, "JSON nesting is deeper than 128 levels (at byte 163)"},
    {"json_syntax_error.gltf", LoadStatus::Input,
     "[json.exception.parse_error.101] parse error at line 1, column 28: syntax error while parsing object key - "
     "unexpected end of input; expected string literal"},
    {"glb_truncated_header.glb", LoadStatus::Input,
     "GLB header: the file is 8 bytes, shorter than a GLB header and JSON chunk header (20)"},
    {"glb_length_mismatch.glb", LoadStatus::Input, "GLB header: the header's length 4096 differs from the file size 828"},
    {"glb_json_chunk_overrun.glb", LoadStatus::Input,
     "GLB chunk 0: the JSON chunk's length 4294967280 runs past the end of the file (828 bytes)"},
    {"glb_bin_chunk_overrun.glb", LoadStatus::Input,
     "GLB chunk 1: the BIN chunk's length 2147483632 runs past the end of the file (828 bytes)"},
    {"glb_version_1.glb", LoadStatus::Unsupported, "GLB header: GLB version 1 is not supported (only 2)"},
    {"glb_json_too_deep.glb", LoadStatus::Input, "GLB chunk 0: JSON nesting is deeper than 128 levels (at byte 137)"},
    // Confined file access.
    {"buffer_uri_absolute.gltf", LoadStatus::Input,
     "buffers[0].uri: cannot read buffer file '/etc/passwd': it is an absolute path; only paths relative to the "
     "asset's folder are read"},
    {"buffer_uri_dotdot.gltf", LoadStatus::Input,
     "buffers[0].uri: cannot read buffer file '../hostile/triangle.bin': it climbs out of the asset's folder with '..'"},
    {"buffer_uri_scheme.gltf", LoadStatus::Input,
     "buffers[0].uri: cannot read buffer file 'https://example.com/triangle.bin': it uses the scheme 'https:'; only "
     "data: URIs and relative paths are read"},
    {"buffer_uri_nul_byte.gltf", LoadStatus::Input,
     "buffers[0].uri: cannot read buffer file 'triangle.bin\\x00.png': it contains a NUL byte"},
    {"buffer_uri_directory.gltf", LoadStatus::Input,
     "buffers[0].uri: cannot read buffer file 'a_folder': it names a folder, not a file"},
    {"buffer_uri_symlink_escape.gltf", LoadStatus::Input,
     "buffers[0].uri: cannot read buffer file 'escape_link.bin': it resolves through a symbolic link to a file "
     "outside the asset's folder"},
    {"buffer_uri_missing.gltf", LoadStatus::Input,
     "buffers[0].uri: cannot read buffer file 'missing.bin': it names no existing file"},
    {"image_uri_dotdot.gltf", LoadStatus::Input,
     "images[0].uri: cannot read image file '../hostile/texture.png': it climbs out of the asset's folder with '..'"},
    // Buffer views and accessors.
    {"buffer_view_buffer_out_of_range.gltf", LoadStatus::Input,
     "bufferViews[0].buffer: buffer index 4 is out of range (the file has 1)"},
    {"buffer_view_overrun.gltf", LoadStatus::Input,
     "bufferViews[3].byteLength: bufferView (offset 96, length 600) does not fit in buffers[0] (104 bytes)"},
    {"buffer_view_stride_too_small.gltf", LoadStatus::Input,
     "bufferViews[0].byteStride: byteStride 8 is smaller than the 12-byte elements of accessors[0]"},
    {"accessor_buffer_view_out_of_range.gltf", LoadStatus::Input,
     "accessors[1].bufferView: bufferView index 17 is out of range (the file has 4)"},
    {"accessor_overrun.gltf", LoadStatus::Input,
     "accessors[0].byteOffset: accessor (offset 4, 3 elements of 12 bytes, stride 12) does not fit in bufferViews[0] "
     "(36 bytes)"},
    {"accessor_count_overflow.gltf", LoadStatus::Input,
     "accessors[0].byteOffset: accessor (offset 0, 4611686018427387904 elements of 12 bytes, stride 12) does not fit "
     "in bufferViews[0] (36 bytes)"},
    {"accessor_component_type_unknown.gltf", LoadStatus::Input, "accessors[2].componentType: unknown component type 5130"},
    {"accessor_normalized_float.gltf", LoadStatus::Input, "accessors[2].normalized: a float accessor cannot be normalized"},
    // Attributes and indices.
    {"attribute_accessor_out_of_range.gltf", LoadStatus::Input,
     "meshes[0].primitives[0].attributes.NORMAL: accessor index 9 is out of range (the file has 4)"},
    {"position_not_vec3.gltf", LoadStatus::Input,
     "accessors[0]: POSITION must be VEC3 (used as meshes[0].primitives[0].attributes.POSITION)"},
    {"position_not_float.gltf", LoadStatus::Input,
     "accessors[0]: POSITION must be float (or quantized with KHR_mesh_quantization), not unsigned byte (used as "
     "meshes[0].primitives[0].attributes.POSITION)"},
    {"normal_not_float.gltf", LoadStatus::Input,
     "accessors[1]: NORMAL must be float, not normalized byte (used as meshes[0].primitives[0].attributes.NORMAL)"},
    {"texcoord_unnormalized_byte.gltf", LoadStatus::Input,
     "accessors[2]: TEXCOORD_0 must be float or normalized unsigned byte or short, not unsigned byte (used as "
     "meshes[0].primitives[0].attributes.TEXCOORD_0)"},
    {"tangent_not_vec4.gltf", LoadStatus::Input,
     "accessors[1]: TANGENT must be VEC4 (used as meshes[0].primitives[0].attributes.TANGENT)"},
    {"attribute_count_mismatch.gltf", LoadStatus::Input,
     "meshes[0].primitives[0].attributes.NORMAL: NORMAL has 2 elements, POSITION has 3"},
    {"indices_signed.gltf", LoadStatus::Input,
     "accessors[3].componentType: indices must be unsigned byte, short or int, not short (used as "
     "meshes[0].primitives[0].indices)"},
    {"indices_not_scalar.gltf", LoadStatus::Input,
     "accessors[3].type: indices must be SCALAR (used as meshes[0].primitives[0].indices)"},
    {"indices_out_of_range.gltf", LoadStatus::Input,
     "accessors[3]: index 7 at position 2 is not below the vertex count 3 of meshes[0].primitives[0]"},
    {"position_not_finite.gltf", LoadStatus::Input,
     "accessors[0]: POSITION has a non-finite value at element 1 (used as meshes[0].primitives[0].attributes.POSITION)"},
    {"normal_not_finite.gltf", LoadStatus::Input,
     "accessors[1]: NORMAL has a non-finite value at element 1 (used as meshes[0].primitives[0].attributes.NORMAL)"},
    {"primitive_mode_unknown.gltf", LoadStatus::Input, "meshes[0].primitives[0].mode: unknown primitive mode 9"},
    {"primitive_material_out_of_range.gltf", LoadStatus::Input,
     "meshes[0].primitives[0].material: material index 3 is out of range (the file has 0)"},
    // The node graph and scenes, over all nodes.
    {"node_cycle_unreached.gltf", LoadStatus::Input, "nodes[1]: node is its own ancestor (a cycle in the node graph)"},
    {"node_two_parents.gltf", LoadStatus::Input,
     "nodes[1].children[0]: nodes[2] already has the parent nodes[0]; the node graph must be a tree"},
    {"node_own_child.gltf", LoadStatus::Input, "nodes[0].children[0]: node is its own child"},
    {"node_child_out_of_range.gltf", LoadStatus::Input, "nodes[0].children[0]: node index 5 is out of range (the file has 1)"},
    {"node_mesh_out_of_range.gltf", LoadStatus::Input, "nodes[0].mesh: mesh index 2 is out of range (the file has 1)"},
    {"node_translation_wrong_length.gltf", LoadStatus::Input, "nodes[0].translation: translation must have 3 numbers, not 2"},
    {"node_too_deep.gltf", LoadStatus::Input, "nodes[1001]: node hierarchy is deeper than 1000 levels"},
    {"scene_node_out_of_range.gltf", LoadStatus::Input, "scenes[0].nodes[1]: node index 3 is out of range (the file has 1)"},
    {"scene_root_has_parent.gltf", LoadStatus::Input,
     "scenes[0].nodes[1]: nodes[1] is a child of nodes[0] and cannot be a scene root"},
    {"default_scene_out_of_range.gltf", LoadStatus::Input, "scene: scene index 2 is out of range (the file has 1)"},
    {"scene_without_mesh.gltf", LoadStatus::Input, "scenes: the scene has no mesh to render"},
    {"camera_yfov_invalid.gltf", LoadStatus::Input, "cameras[0].perspective.yfov: yfov must be in (0, pi)"},
    {"skin_joint_out_of_range.gltf", LoadStatus::Input, "skins[0].joints[1]: node index 8 is out of range (the file has 1)"},
    {"animation_target_out_of_range.gltf", LoadStatus::Input,
     "animations[0].channels[0].target.node: node index 6 is out of range (the file has 1)"},
    // Unsupported: exit 5, naming the feature.
    {"points_only.gltf", LoadStatus::Unsupported,
     "meshes[0].primitives[0].mode: the scene has only points and lines, which the tool does not draw"},
    {"required_extension_unsupported.gltf", LoadStatus::Unsupported,
     "extensionsRequired: required extension EXT_mesh_gpu_instancing is not supported"},
    // Materials, textures, images.
    {"material_texture_out_of_range.gltf", LoadStatus::Input,
     "materials[0].pbrMetallicRoughness.baseColorTexture.index: texture index 4 is out of range (the file has 1)"},
    {"texture_source_out_of_range.gltf", LoadStatus::Input, "textures[0].source: image index 3 is out of range (the file has 1)"},
    {"texture_sampler_out_of_range.gltf", LoadStatus::Input,
     "textures[0].sampler: sampler index 0 is out of range (the file has 0)"},
    {"image_not_an_image.gltf", LoadStatus::Input, "images[0]: not a PNG, JPEG, WebP, HDR or EXR image"},
    {"image_buffer_view_overrun.gltf", LoadStatus::Input,
     "bufferViews[4].byteLength: bufferView (offset 64, length 4000) does not fit in buffers[0] (104 bytes)"},
    {"image_too_many_pixels.gltf", LoadStatus::Input,
     "images[0]: image is 10000x9000 pixels, over the pixels limit of 67108864 (raise it with --limit pixels=N)"},
    // Found by fuzz_loader (docs/fuzzing.md): a mutated Draco stream on which libdraco's
    // texture-coordinate prediction runs for seconds before it fails; one line, exit 2.
    {"fuzz_draco_slow_texcoords.glb", LoadStatus::Input,
     "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression: Draco cannot decode the mesh (Failed to decode "
     "point attributes.)"},
    // The malformed JPEG that made stb_image read past its Huffman table (libjpeg-turbo's reason).
    {"image_jpeg_bad_huffman.glb", LoadStatus::Input,
     "images[1]: cannot read the header of the jpg image (Bogus Huffman table definition)"},
    // A fuzz finding: a zTXt chunk that claims 2 GB the file does not have (skipped, not allocated).
    {"image_png_chunk_claims_2gb.gltf", LoadStatus::Input, "images[0]: cannot decode the png image (the data ends early)"},
    // EXT_lights_image_based as conventions.md describes it.
    {"ibl_light_out_of_range.gltf", LoadStatus::Input,
     "scenes[0].extensions.EXT_lights_image_based.light: light index 2 is out of range"},
    {"ibl_rotation_zero.gltf", LoadStatus::Input,
     "extensions.EXT_lights_image_based.lights[0].rotation: rotation is zero or not finite"},
    {"ibl_intensity_negative.gltf", LoadStatus::Input,
     "extensions.EXT_lights_image_based.lights[0].intensity: intensity must be a finite number >= 0"},
    {"ibl_size_not_power_of_two.gltf", LoadStatus::Input,
     "extensions.EXT_lights_image_based.lights[0].specularImageSize: specularImageSize must be a power of two"},
    {"ibl_face_index_out_of_range.gltf", LoadStatus::Input,
     "extensions.EXT_lights_image_based.lights[0].specularImages[0][5]: image index is out of range"},
    {"ibl_face_count_wrong.gltf", LoadStatus::Input,
     "extensions.EXT_lights_image_based.lights[0].specularImages[0]: each mip level needs 6 image indices"},
    {"ibl_face_size_mismatch.gltf", LoadStatus::Input,
     "images[0]: face is 4x4, specularImageSize says 8 (used as "
     "extensions.EXT_lights_image_based.lights[0].specularImages[0][0])"},
    {"ibl_irradiance_wrong_shape.gltf", LoadStatus::Input,
     "extensions.EXT_lights_image_based.lights[0].irradianceCoefficients: must be 9 rows of 3 finite numbers"},
};

struct WarningCase {
  const char* file;
  const char* warning;
};

// Recoverable oddities: the load succeeds with exactly this warning.
const WarningCase kWarnings[] = {
    {"image_unused_broken.gltf", "images[0]: not a PNG, JPEG, WebP, HDR or EXR image (the image is not used)"},
    {"normal_zero_length.gltf", "meshes[0].primitives[0].attributes.NORMAL: 1 zero-length normals"},
    {"ibl_rotation_not_unit.gltf", "extensions.EXT_lights_image_based.lights[0].rotation: rotation is not of unit length; normalised"},
};

bool load(const std::string& path, const LoadOptions& o, Scene* scene, LoadError* err) {
  return loadScene(path, o, scene, err);
}

TEST(Hostile, EveryCorpusFileFailsWithItsMessage) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.file);
    const std::string path = kDir + c.file;
    Scene scene;
    LoadError err;
    ASSERT_FALSE(load(path, LoadOptions(), &scene, &err));
    EXPECT_EQ(int(err.status), int(c.status));
    EXPECT_EQ(err.message, path + ": " + c.message);
  }
}

TEST(Hostile, RecoverableOdditiesAreWarnings) {
  for (const WarningCase& c : kWarnings) {
    SCOPED_TRACE(c.file);
    Scene scene;
    LoadError err;
    ASSERT_TRUE(load(kDir + c.file, LoadOptions(), &scene, &err)) << err.message;
    EXPECT_EQ(scene.warnings, std::vector<std::string>{c.warning});
  }
}

TEST(Hostile, TheCorpusIsCovered) {
  // Every broken file of the folder has a line above; the fine ones are listed here.
  std::set<std::string> listed = {"buffer_uri_ok.gltf", "texture_ok.gltf", "ibl_ok.gltf"};
  for (const Case& c : kCases) listed.insert(c.file);
  for (const WarningCase& c : kWarnings) listed.insert(c.file);
  for (const auto& e : fs::directory_iterator(kDir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") {
      EXPECT_TRUE(listed.count(e.path().filename().string())) << e.path();
    }
  }
}

TEST(Hostile, ValidNeighboursLoad) {
  for (const char* f : {"buffer_uri_ok.gltf", "texture_ok.gltf", "ibl_ok.gltf"}) {
    SCOPED_TRACE(f);
    Scene scene;
    LoadError err;
    ASSERT_TRUE(load(kDir + f, LoadOptions(), &scene, &err)) << err.message;
    EXPECT_TRUE(scene.warnings.empty());
  }
}

// The packaged libtinygltf segfaults on this in its recursive parser (200 KB, 100 000
// nested arrays in extras); the depth scan refuses it first.
TEST(Hostile, HundredThousandNestedArrays) {
  const fs::path dir = fs::path(GP_BINARY_DIR) / "hostile-test";
  fs::create_directories(dir);
  const std::string path = (dir / "nested_100000.gltf").string();
  std::ofstream(path) << "{\"asset\":{\"version\":\"2.0\"},\"extras\":" << std::string(100000, '[')
                      << std::string(100000, ']') << "}";
  Scene scene;
  LoadError err;
  ASSERT_FALSE(load(path, LoadOptions(), &scene, &err));
  EXPECT_EQ(err.message, path + ": JSON nesting is deeper than 128 levels (at byte 163)");
}

TEST(Hostile, Limits) {
  Scene scene;
  LoadError err;
  LoadOptions o;
  o.limits.file_bytes = 4096;
  ASSERT_FALSE(load(kDir + "node_too_deep.gltf", o, &scene, &err));
  EXPECT_EQ(err.message, kDir + "node_too_deep.gltf: the file is " +
                             std::to_string(fs::file_size(kDir + "node_too_deep.gltf")) +
                             " bytes, over the file limit of 4096 bytes (raise it with --limit file=MB)");
  o = LoadOptions();
  o.limits.buffer_bytes = 64;
  ASSERT_FALSE(load(kDir + "buffer_uri_ok.gltf", o, &scene, &err));
  EXPECT_EQ(err.message, kDir +
                             "buffer_uri_ok.gltf: buffers[0].uri: cannot read buffer file 'triangle.bin': it is 104 "
                             "bytes, over the buffer limit of 64 bytes (raise it with --limit buffer=MB)");
  ASSERT_FALSE(load(kDir + "texture_ok.gltf", o, &scene, &err));  // a data: URI buffer
  EXPECT_EQ(err.message, kDir +
                             "texture_ok.gltf: buffers[0]: the buffer is 104 bytes, over the buffer limit of 64 "
                             "bytes (raise it with --limit buffer=MB)");
  o = LoadOptions();
  o.limits.pixels = 15;
  ASSERT_FALSE(load(kDir + "texture_ok.gltf", o, &scene, &err));
  EXPECT_EQ(err.message, kDir +
                             "texture_ok.gltf: images[0]: image is 4x4 pixels, over the pixels limit of 15 (raise "
                             "it with --limit pixels=N)");
  o.limits.pixels = 16;
  EXPECT_TRUE(load(kDir + "texture_ok.gltf", o, &scene, &err)) << err.message;
  o = LoadOptions();
  o.limits.decoded_bytes = 200;
  ASSERT_FALSE(load(kDir + "texture_ok.gltf", o, &scene, &err));
  EXPECT_EQ(err.message, kDir +
                             "texture_ok.gltf: meshes[0].primitives[0]: decoding the scene needs more than the "
                             "decoded limit of 200 bytes (raise it with --limit decoded=MB)");
}

// --- The command line: exit codes, --limit, --timeout and the supervisor.

using Result = gp::test::CliResult;
Result run(const std::string& args, const std::string& env = "") { return gp::test::runCli(args, env); }
// The test build of the command line, whose workers stall or crash on request (GP_TEST_HOOKS).
Result runHooked(const std::string& args, const std::string& env) { return gp::test::runBinary(GP_TEST_CLI, args, env); }

fs::path scratch(const std::string& name) { return gp::test::scratchDir("hostile-test", name); }

TEST(HostileCli, ExitCodesAndMessages) {
  const fs::path d = scratch("codes");
  Result r = run("render " + kDir + "indices_out_of_range.gltf -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, kDir +
                          "indices_out_of_range.gltf: accessors[3]: index 7 at position 2 is not below the vertex "
                          "count 3 of meshes[0].primitives[0]\n");
  r = run("render " + kDir + "required_extension_unsupported.gltf -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 5);
  r = run("render " + kDir + "image_unused_broken.gltf --size 16 -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, "warning: " + kDir +
                          "image_unused_broken.gltf: images[0]: not a PNG, JPEG, WebP, HDR or EXR image "
                          "(the image is not used)\n");
  EXPECT_TRUE(fs::exists(d / "a.png"));
}

TEST(HostileCli, LimitOption) {
  const fs::path d = scratch("limit");
  Result r = run("render " + kDir + "texture_ok.gltf --limit pixels=0 -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output,
            "gltf-preview: --limit pixels=0: expected file=MB, buffer=MB, decoded=MB or pixels=N with a "
            "positive whole number (see --help)\n");
  r = run("render " + kDir + "texture_ok.gltf --limit size=3 -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 1);
  r = run("render " + kDir + "texture_ok.gltf --limit file=1,pixels=15 -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, kDir +
                          "texture_ok.gltf: images[0]: image is 4x4 pixels, over the pixels limit of 15 (raise it "
                          "with --limit pixels=N)\n");
  r = run("render " + kDir + "image_too_many_pixels.gltf --limit pixels=100000000 -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 2);  // past the limit, the header-only PNG then fails to decode
  EXPECT_NE(r.output.find("image_too_many_pixels.gltf: images[0]: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("pixels limit"), std::string::npos) << r.output;
  r = run("--help");
  EXPECT_NE(r.output.find("--limit file=MB,buffer=MB,pixels=N,decoded=MB"), std::string::npos);
  EXPECT_NE(r.output.find("--timeout SECONDS"), std::string::npos);
}

TEST(HostileCli, TimeoutStopsAStuckRenderAndTheBatchGoesOn) {
  const fs::path d = scratch("timeout");
  const std::string ok = kDir + "texture_ok.gltf", stuck = kDir + "buffer_uri_ok.gltf";
  // The deadline holds for every worker: generous, so that the good file renders in time
  // on a loaded machine or under the sanitizers; the stall is far longer.
  Result r = runHooked("render " + stuck + " " + ok + " --size 16 -q --timeout 15 --out-dir " + d.string(),
                       "GP_TEST_MATCH=buffer_uri_ok GP_TEST_STALL_MS=600000");
  EXPECT_EQ(r.code, 6);
  EXPECT_EQ(r.output, stuck + ": the render took longer than --timeout 15 s and was stopped\n");
  EXPECT_FALSE(fs::exists(d / "buffer_uri_ok.png"));
  EXPECT_TRUE(fs::exists(d / "texture_ok.png"));
  // Without the stall both render, each in its own worker.
  r = run("render " + stuck + " " + ok + " --size 16 --timeout 60 --out-dir " + d.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "buffer_uri_ok.png"));
  r = run("render " + ok + " --size 16 --timeout 0 -o " + (d / "a.png").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output, "gltf-preview: --timeout needs SECONDS, more than 0 and at most 86400 (see --help)\n");
}

TEST(HostileCli, AWorkerCrashIsExit3AndOutranksTheRest) {
  const fs::path d = scratch("crash");
  const std::string ok = kDir + "texture_ok.gltf", crash = kDir + "buffer_uri_ok.gltf";
  const std::string bad = kDir + "indices_out_of_range.gltf";
  Result r = runHooked("render " + crash + " " + ok + " " + bad + " --size 16 --timeout 60 --out-dir " + d.string(),
                       "GP_TEST_MATCH=buffer_uri_ok GP_TEST_CRASH=1");
  // cli.md's batch order: 3 before 6, 7, 2, 5, 4, 0.
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find(crash + ": the render crashed (signal 6 SIGABRT)\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad + ": accessors[3]: index 7"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(d / "texture_ok.png"));
}

// The shipped binary has none of those hooks: the same variables change nothing there.
TEST(HostileCli, TheShippedBinaryHasNoWorkerHooks) {
  const fs::path d = scratch("no_hooks");
  const std::string ok = kDir + "buffer_uri_ok.gltf";
  Result r = run("render " + ok + " --size 16 --timeout 60 -o " + (d / "a.png").string(), "GP_TEST_CRASH=1");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "a.png"));
  r = run("render " + ok + " --size 16 --timeout 30 -o " + (d / "b.png").string(), "GP_TEST_STALL_MS=600000");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "b.png"));
}

}  // namespace
