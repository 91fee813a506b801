#include "cli/info_command.h"

#include <algorithm>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "image_levels.h"
#include "loader.h"
#include "plan/plan.h"
#include "plan/settings.h"

namespace gp {
namespace {

using Json = nlohmann::ordered_json;

const char* frameName(TangentFrame f) {
  switch (f) {
    case TangentFrame::Worksheet: return "worksheet";
    case TangentFrame::Gltf: return "gltf";
    case TangentFrame::Uv: return "uv";
    case TangentFrame::None: break;
  }
  return "none";
}

const char* alphaName(AlphaMode m) {
  switch (m) {
    case AlphaMode::Mask: return "MASK";
    case AlphaMode::Blend: return "BLEND";
    case AlphaMode::Opaque: break;
  }
  return "OPAQUE";
}

// "#define A\n#define B\n" -> ["A", "B"]
Json defineList(const std::string& defines) {
  Json list = Json::array();
  std::istringstream in(defines);
  std::string line;
  const std::string prefix = "#define ";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) list.push_back(line.substr(prefix.size()));
  return list;
}

Json vec3Json(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }

}  // namespace

std::string sceneInfoJson(const Scene& scene, const Options& options) {
  Json j;
  j["file"] = scene.file;
  j["scene"] = scene.scene_index >= 0 ? Json(scene.scene_index) : Json(nullptr);
  size_t primitives = 0, vertices = 0, triangles = 0;
  for (const auto& m : scene.meshes)
    for (const auto& p : m.primitives) {
      ++primitives;
      vertices += p.positions.size();
      triangles += p.indices.size() / 3;
    }
  Json counts;
  counts["nodes"] = scene.file_nodes;
  counts["mesh_instances"] = scene.instances.size();
  counts["meshes"] = scene.meshes.size();
  counts["primitives"] = primitives;
  // As uploaded: after strips and fans become lists and flat normals unweld the vertices.
  counts["vertices"] = vertices;
  counts["triangles"] = triangles;
  counts["materials"] = scene.materials.size();
  counts["textures"] = scene.file_textures;
  counts["images"] = scene.image_sizes.size();
  counts["cameras"] = scene.cameras.size();
  j["counts"] = counts;
  // The plan of these options (viewer/plan/plan.h): what the renderer compiles and uploads.
  const RenderSettings settings = renderSettings(options);
  const ScenePlan plan = planFor(scene, settings, roughEnvironment(scene, settings));
  Json images = Json::array();
  // The level render and thumbnail decode and upload for these options (--size, --ssaa,
  // --camera): plan/levels.h.
  const std::vector<int> levels = imageLevels(scene, options);
  for (size_t i = 0; i < scene.image_sizes.size(); ++i) {
    // The channels the materials read (kept of an RGB(A) image at decode): "RGBA", "GB", "R".
    const ChannelRun run = channelsRead(scene.materials, int(i));
    // The texture the plan uploads of it: its format and whether it has mipmaps; null when
    // no variant of these options samples it.
    // A packed map (plan.h) has none: "in_alpha_of" names the textures whose alpha carries it;
    // such a texture's "alpha" names the image and component it carries.
    const TexturePlan* t = plan.texture(int(i));
    Json texture = t ? Json({{"format", textureFormatName(t->format)}, {"srgb", t->srgb}, {"mipmaps", t->mipmaps}})
                     : Json(nullptr);
    if (t && t->alpha.image >= 0)
      texture["alpha"] = Json({{"image", t->alpha.image}, {"component", std::string(1, "RGBA"[t->alpha.component])}});
    if (const std::vector<int> hosts = plan.carriers(int(i)); !t && !hosts.empty())
      texture = Json({{"in_alpha_of", hosts}});
    images.push_back({{"index", i}, {"width", scene.image_sizes[i].first}, {"height", scene.image_sizes[i].second}, {"level", i < levels.size() ? levels[i] : 0}, {"channels_read", std::string("RGBA").substr(size_t(run.first), size_t(run.count))}, {"texture", texture}});
  }
  j["images"] = images;
  j["extensions_used"] = scene.extensions_used;
  j["extensions_required"] = scene.extensions_required;
  // What the compression extensions decoded: each object, its bytes in the file and decoded.
  Json compressed = Json::array();
  for (const auto& d : scene.decoded_streams)
    compressed.push_back({{"extension", d.extension}, {"path", d.path}, {"compressed_bytes", d.compressed_bytes}, {"decoded_bytes", d.decoded_bytes}});
  j["compressed"] = compressed;

  const BoundingSphere sphere = worldBoundingSphere(scene);
  if (sphere.empty) {
    j["bounds"] = nullptr;
  } else {
    j["bounds"] = {{"min", vec3Json(sphere.min)}, {"max", vec3Json(sphere.max)}, {"center", vec3Json(sphere.center)}, {"radius", sphere.radius}};
  }

  // The variants the renderer compiles for these options (the plan's).
  Json prims = Json::array();
  for (const PrimitivePlan& pp : plan.primitives) {
    const Primitive& p = scene.meshes[size_t(pp.mesh)].primitives[size_t(pp.primitive)];
    const Material* mat = p.material >= 0 ? &scene.materials[size_t(p.material)] : nullptr;
    const ShaderKey& key = pp.key;
    Json e;
    e["path"] = p.path;
    e["material"] = p.material >= 0 ? Json(p.material) : Json(nullptr);
    e["vertices"] = p.positions.size();
    e["triangles"] = p.indices.size() / 3;
    e["texcoord_sets"] = int(p.hasTexcoordSet(0)) + int(p.hasTexcoordSet(1));
    e["alpha_mode"] = alphaName(mat ? mat->alpha_mode : AlphaMode::Opaque);
    e["double_sided"] = mat && mat->double_sided;
    e["tangent_frame"] = frameName(pp.tangent_frame);
    e["generated_tangents"] = pp.generate_tangents;
    e["shading"] = key.pbr ? "pbr" : "worksheet";
    e["shader_defines"] = defineList(key.defines());
    prims.push_back(e);
  }
  j["part"] = options.part;
  j["shading"] = settings.shading == Shading::Pbr ? "pbr" : settings.shading == Shading::Worksheet ? "worksheet"
                                                                                                   : "auto";
  j["primitives"] = prims;
  // The environment the load chose: the file's light, --env (at --env-size), the built-in
  // sky or none.
  Json env = {{"kind", scene.env_kind == EnvKind::Cube ? "cube" : scene.env_kind == EnvKind::BuiltIn ? "builtin"
                                                                                                     : "none"}};
  if (scene.env_kind == EnvKind::Cube && scene.environment) {
    env["source"] = scene.environment->source;
    env["face_size"] = scene.environment->faces[0].width;
    env["light_mip_levels"] = scene.environment->rough_levels.size();
    env["intensity"] = scene.environment->intensity;
  }
  j["environment"] = env;
  // What the variants read of the environment (environmentNeeds): uploaded or computed only
  // where true.
  const EnvironmentNeeds& needs = plan.environment;
  j["environment_data"] = {{"irradiance_sh", needs.irradiance_sh},
                           {"brdf_table", needs.brdf_table},
                           {"prefiltered_cube", needs.prefiltered},
                           {"builtin_sky_cube", needs.builtin_cube}};
  j["background_shader_defines"] = plan.background_pass ? defineList(plan.background_key.defines()) : Json(nullptr);
  j["warnings"] = scene.warnings;
  return j.dump(2);
}

int infoCommand(const Options& options) {
  if (options.inputs.size() != 1) {
    std::cerr << "gltf-preview: info needs exactly one SCENE (see --help)\n";
    return exit_code::kUsage;
  }
  // Image sizes come from the headers the validation probes; nothing needs decoding.
  Scene scene;
  LoadError le;
  if (!loadScene(options.inputs[0], loadOptions(options, LoadPurpose::Info), &scene, &le)) {
    std::cerr << le.message << "\n";
    return exitCodeOf(le.status);
  }
  std::cout << sceneInfoJson(scene, options) << "\n";
  return exit_code::kOk;
}

}  // namespace gp
