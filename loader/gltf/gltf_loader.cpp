#include <tiny_gltf.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <system_error>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "environment/panorama.h"
#include "environment/prefilter.h"
#include "extension.h"
#include "gltf/compressed.h"
#include "gltf/fs_confine.h"
#include "gltf/tangents.h"
#include "gltf/validate.h"
#include "image/image.h"
#include "loader.h"

namespace gp {
namespace fs = std::filesystem;
using detail::CheckedLight;
using detail::fail;
using detail::Failure;
using detail::idx;
namespace {

constexpr const char* kIbl = "EXT_lights_image_based";
constexpr const char* kTextureTransform = "KHR_texture_transform";
constexpr const char* kUnlit = "KHR_materials_unlit";
constexpr const char* kEmissiveStrength = "KHR_materials_emissive_strength";

// Encoded bytes of each image, kept by the image hook while tinygltf parses;
// decoding waits until the scene is validated and known to use the image.
struct HookContext {
  tinygltf::Model* model = nullptr;
  std::vector<std::string> problems;  // per image index, "" when fine
};

bool keepImageBytes(tinygltf::Image* image, const int image_idx, std::string*, std::string*,
                    int, int, const unsigned char* bytes, int size, void* user) {
  auto* ctx = static_cast<HookContext*>(user);
  if (image_idx < 0) return false;
  if (ctx->problems.size() <= size_t(image_idx)) ctx->problems.resize(size_t(image_idx) + 1);
  image->width = image->height = -1;
  image->image.clear();
  if (image->bufferView >= 0) {
    // tinygltf hands over &buffer.data[byteOffset] with byteLength unchecked.
    const auto& views = ctx->model->bufferViews;
    if (size_t(image->bufferView) >= views.size()) {
      ctx->problems[size_t(image_idx)] = "bufferView index " + std::to_string(image->bufferView) + " is out of range";
      return true;
    }
    const auto& view = views[size_t(image->bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= ctx->model->buffers.size()) {
      ctx->problems[size_t(image_idx)] = "the buffer of bufferViews[" + std::to_string(image->bufferView) + "] is out of range";
      return true;
    }
    const size_t buffer_size = ctx->model->buffers[size_t(view.buffer)].data.size();
    if (view.byteOffset > buffer_size || view.byteLength > buffer_size - view.byteOffset) {
      ctx->problems[size_t(image_idx)] = "bufferViews[" + std::to_string(image->bufferView) + "] does not fit in its buffer";
      return true;
    }
  }
  if (size <= 0 || !bytes) {
    ctx->problems[size_t(image_idx)] = "image has no data";
    return true;
  }
  image->image.assign(bytes, bytes + size);
  return true;
}

// Of a validated node: lengths and finiteness are checked by validateModel.
glm::dmat4 localMatrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::dmat4 m;
    for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = node.matrix[size_t(i)];
    return m;
  }
  glm::dmat4 m(1.0);
  if (node.translation.size() == 3)
    m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) {
    const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (glm::dot(q, q) > 0.0) m = m * glm::mat4_cast(glm::normalize(q));
  }
  if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

const tinygltf::Value* member(const tinygltf::Value& v, const char* key) {
  if (!v.IsObject() || !v.Has(key)) return nullptr;
  return &v.Get(key);
}

// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * (uv, 1). R is, row by
// row, [cos sin; -sin cos]: counter-clockwise in glTF's V-down UV space, as three.js, Babylon.js
// and the TextureTransformTest sample have it (the README's column-major GLSL listing is the
// transpose: KhronosGroup/glTF#1563).
glm::mat3 textureTransformMatrix(const tinygltf::Value& x) {
  auto number = [&](const char* key, int k, double fallback) {
    const auto* v = member(x, key);
    return v && v->IsArray() && int(v->ArrayLen()) > k ? v->Get(k).GetNumberAsDouble() : fallback;
  };
  const auto* rot_v = member(x, "rotation");
  const double r = rot_v && rot_v->IsNumber() ? rot_v->GetNumberAsDouble() : 0.0;
  const float c = float(std::cos(r)), s = float(std::sin(r));
  glm::mat3 t(1.0f), rot(1.0f), scale(1.0f);
  t[2] = glm::vec3(float(number("offset", 0, 0.0)), float(number("offset", 1, 0.0)), 1.0f);
  rot[0] = glm::vec3(c, -s, 0.0f);  // glm is column-major: columns of [cos sin; -sin cos]
  rot[1] = glm::vec3(s, c, 0.0f);
  scale[0][0] = float(number("scale", 0, 1.0));
  scale[1][1] = float(number("scale", 1, 1.0));
  return t * rot * scale;
}

// A camera world matrix without scale or shear: unit, orthogonal columns (to 1e-6).
bool isRigid(const glm::dmat4& m) {
  const glm::dvec3 c[3] = {glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2])};
  constexpr double kTol = 1e-6;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(glm::dot(c[i], c[i]) - 1.0) > kTol) return false;
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(glm::dot(c[i], c[j])) > kTol) return false;
  }
  return true;
}

}  // namespace

class SceneBuilder {
 public:
  // `m` has passed validateModel, whose findings are `v`; the builder trusts them.
  SceneBuilder(const tinygltf::Model& m, const detail::Validation& v, const LoadOptions& opt, Scene* s)
      : m_(m),
        v_(v),
        opt_(opt),
        s_(s),
        reader_(m) {}

  void build() {
    for (const auto& e : m_.extensionsUsed) s_->extensions_used.push_back(e);
    for (const auto& e : m_.extensionsRequired) s_->extensions_required.push_back(e);
    s_->images.resize(m_.images.size());
    s_->image_sizes = v_.image_sizes;
    s_->image_headers = v_.image_headers;
    s_->scene_index = v_.scene_index;
    s_->file_nodes = int(m_.nodes.size());
    s_->file_textures = int(m_.textures.size());
    buildMaterials();
    buildCameras();
    buildNodes();
    buildEnvironment();
    if (opt_.image_levels) levels_ = opt_.image_levels(*s_);
    decodeUsedImages();
  }

  // The first primitive skipped as points or lines, "" when none.
  const std::string& pointsOrLines() const { return points_or_lines_; }

 private:
  void warn(const std::string& path, const std::string& what) {
    s_->warnings.push_back(path + ": " + what);
  }

  TextureRef textureRef(int texture, int texcoord, const tinygltf::ExtensionMap& extensions,
                        const std::string& path, bool srgb) {
    TextureRef ref;
    if (texture < 0) return ref;
    const auto& t = m_.textures[size_t(texture)];
    if (t.source < 0) return ref;  // validateModel warned
    const auto tt = extensions.find(kTextureTransform);
    if (tt != extensions.end()) {
      // validateModel checked the fields' types and finiteness.
      const tinygltf::Value& x = tt->second;
      ref.uv_transform = textureTransformMatrix(x);
      ref.has_uv_transform = true;
      if (const auto* tc = member(x, "texCoord")) texcoord = tc->GetNumberAsInt();
    }
    if (texcoord > 1) {
      warn(path + ".texCoord", "TEXCOORD_" + std::to_string(texcoord) +
                                   " is not read (only TEXCOORD_0 and TEXCOORD_1); the texture is ignored");
      return TextureRef();
    }
    ref.image = t.source;
    ref.texcoord = texcoord;
    if (t.sampler >= 0) {
      const auto& smp = m_.samplers[size_t(t.sampler)];
      if (smp.minFilter > 0) ref.sampler.min_filter = smp.minFilter;
      if (smp.magFilter > 0) ref.sampler.mag_filter = smp.magFilter;
      ref.sampler.wrap_s = smp.wrapS;
      ref.sampler.wrap_t = smp.wrapT;
    }
    image_srgb_[size_t(t.source)] = srgb;
    return ref;
  }

  void buildMaterials() {
    image_srgb_.assign(m_.images.size(), false);
    for (size_t i = 0; i < m_.materials.size(); ++i) {
      const auto& gm = m_.materials[i];
      const std::string path = idx("materials", i);
      Material mat;
      mat.name = gm.name;
      const auto& pbr = gm.pbrMetallicRoughness;
      mat.base_color_factor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                        pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
      mat.metallic_factor = float(pbr.metallicFactor);
      mat.roughness_factor = float(pbr.roughnessFactor);
      mat.base_color_texture = textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                          pbr.baseColorTexture.extensions,
                                          path + ".pbrMetallicRoughness.baseColorTexture", true);
      mat.normal_texture = textureRef(gm.normalTexture.index, gm.normalTexture.texCoord,
                                      gm.normalTexture.extensions, path + ".normalTexture", false);
      mat.normal_scale = float(gm.normalTexture.scale);
      mat.metallic_roughness_texture =
          textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                     pbr.metallicRoughnessTexture.extensions, path + ".pbrMetallicRoughness.metallicRoughnessTexture", false);
      mat.occlusion_texture = textureRef(gm.occlusionTexture.index, gm.occlusionTexture.texCoord,
                                         gm.occlusionTexture.extensions, path + ".occlusionTexture", false);
      mat.occlusion_strength = float(gm.occlusionTexture.strength);
      mat.emissive_texture = textureRef(gm.emissiveTexture.index, gm.emissiveTexture.texCoord,
                                        gm.emissiveTexture.extensions, path + ".emissiveTexture", true);
      if (gm.emissiveFactor.size() == 3)
        mat.emissive_factor = glm::vec3(gm.emissiveFactor[0], gm.emissiveFactor[1], gm.emissiveFactor[2]);
      if (auto es = gm.extensions.find(kEmissiveStrength); es != gm.extensions.end())
        if (const auto* v = member(es->second, "emissiveStrength")) mat.emissive_strength = float(v->GetNumberAsDouble());
      mat.double_sided = gm.doubleSided;
      if (gm.alphaMode == "MASK") mat.alpha_mode = AlphaMode::Mask;
      else if (gm.alphaMode == "BLEND") mat.alpha_mode = AlphaMode::Blend;
      mat.alpha_cutoff = float(gm.alphaCutoff);
      mat.unlit = gm.extensions.count(kUnlit) > 0;
      if (const auto* tf = member(gm.extras, "tangentFrame")) {
        const std::string v = tf->IsString() ? tf->Get<std::string>() : "";
        if (v == "worksheet") mat.tangent_frame = TangentFrameRequest::Worksheet;
        else if (v == "uv") mat.tangent_frame = TangentFrameRequest::Uv;
        else if (v == "gltf") mat.tangent_frame = TangentFrameRequest::Gltf;
        else warn(path + ".extras.tangentFrame", "unknown tangent frame '" + v + "' ignored");
      }
      s_->materials.push_back(std::move(mat));
    }
  }

  void buildCameras() {
    for (size_t i = 0; i < m_.cameras.size(); ++i) {
      const auto& gc = m_.cameras[i];
      const std::string path = idx("cameras", i);
      Camera c;
      c.name = gc.name;
      if (gc.type == "perspective") {
        const auto& p = gc.perspective;
        c.type = Camera::Type::Perspective;
        c.yfov = p.yfov;
        c.znear = p.znear;
        c.zfar = p.zfar;
        c.aspect_ratio = p.aspectRatio;
      } else if (gc.type == "orthographic") {
        const auto& o = gc.orthographic;
        c.type = Camera::Type::Orthographic;
        c.xmag = std::abs(o.xmag);
        c.ymag = std::abs(o.ymag);
        c.znear = o.znear;
        c.zfar = o.zfar;
      }
      s_->cameras.push_back(c);
    }
  }

  void buildNodes() {
    scene_index_ = v_.scene_index;
    mesh_loaded_.assign(m_.meshes.size(), -1);
    // validateModel proved the graph a tree of bounded depth: the walk cannot loop.
    for (int root : v_.roots) visit(root, glm::dmat4(1.0));
  }

  void visit(int node_index, const glm::dmat4& parent) {
    const auto& node = m_.nodes[size_t(node_index)];
    const std::string path = idx("nodes", size_t(node_index));
    const glm::dmat4 world = parent * localMatrix(node);
    if (node.mesh >= 0) {
      if (node.skin >= 0 || !node.weights.empty())
        warn(path, "skins and morph targets are shown in their bind pose");
      loadMesh(node.mesh);
      s_->instances.push_back({mesh_loaded_[size_t(node.mesh)], node_index, world});
    }
    if (node.camera >= 0) {
      const bool seen = std::any_of(s_->camera_instances.begin(), s_->camera_instances.end(),
                                    [&](const CameraInstance& c) { return c.camera == node.camera; });
      if (!seen) {
        s_->camera_instances.push_back({node.camera, node_index, world});
        if (!isRigid(world))
          warn(path, "the camera node's world transform has scale or shear; the view is its inverse as is");
      }
    }
    for (int child : node.children) visit(child, world);
  }

  void loadMesh(int mesh_index) {
    if (mesh_loaded_[size_t(mesh_index)] >= 0) return;
    const auto& gm = m_.meshes[size_t(mesh_index)];
    Mesh mesh;
    mesh.name = gm.name;
    for (size_t p = 0; p < gm.primitives.size(); ++p) {
      const std::string path = idx("meshes", size_t(mesh_index)) + ".primitives[" + std::to_string(p) + "]";
      Primitive prim;
      if (loadPrimitive(gm.primitives[p], path, &prim)) mesh.primitives.push_back(std::move(prim));
    }
    mesh_loaded_[size_t(mesh_index)] = int(s_->meshes.size());
    s_->meshes.push_back(std::move(mesh));
  }

  bool loadPrimitive(const tinygltf::Primitive& gp, const std::string& path, Primitive* prim) {
    const int mode = gp.mode < 0 ? TINYGLTF_MODE_TRIANGLES : gp.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      warn(path + ".mode", "points and lines are not drawn");
      if (points_or_lines_.empty()) points_or_lines_ = path + ".mode";
      return false;
    }
    prim->path = path;
    auto pos_it = gp.attributes.find("POSITION");
    if (pos_it == gp.attributes.end()) {
      warn(path + ".attributes", "primitive has no POSITION and is skipped");
      return false;
    }
    const auto pos = reader_.read(pos_it->second);
    const size_t count = pos.size() / 3;
    prim->positions.resize(count);
    for (size_t i = 0; i < count; ++i) prim->positions[i] = glm::vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    // Types and counts are validated: NORMAL is VEC3, TEXCOORD_0 VEC2, TANGENT VEC4.
    auto attribute = [&](const char* name) -> std::vector<double> {
      auto it = gp.attributes.find(name);
      if (it == gp.attributes.end()) return {};
      return reader_.read(it->second);
    };
    const auto nrm = attribute("NORMAL");
    const auto uv = attribute("TEXCOORD_0");
    const auto uv1 = attribute("TEXCOORD_1");
    const auto tan = attribute("TANGENT");
    const auto col = attribute("COLOR_0");  // VEC3 or VEC4; normalized integers read as [0, 1]
    if (!nrm.empty()) {
      prim->normals.resize(count);
      for (size_t i = 0; i < count; ++i) prim->normals[i] = glm::vec3(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
    }
    if (!uv.empty()) {
      prim->texcoords0.resize(count);
      for (size_t i = 0; i < count; ++i) prim->texcoords0[i] = glm::vec2(uv[2 * i], uv[2 * i + 1]);
    }
    if (!uv1.empty()) {
      prim->texcoords1.resize(count);
      for (size_t i = 0; i < count; ++i) prim->texcoords1[i] = glm::vec2(uv1[2 * i], uv1[2 * i + 1]);
    }
    if (!tan.empty()) {
      prim->tangents.resize(count);
      for (size_t i = 0; i < count; ++i)
        prim->tangents[i] = glm::vec4(tan[4 * i], tan[4 * i + 1], tan[4 * i + 2], tan[4 * i + 3]);
    }
    if (!col.empty() && count > 0) {
      const size_t n = col.size() / count;
      prim->colors0.resize(count);
      for (size_t i = 0; i < count; ++i)
        prim->colors0[i] = glm::vec4(col[n * i], col[n * i + 1], col[n * i + 2], n == 4 ? col[n * i + 3] : 1.0);
    }
    std::vector<uint32_t> indices;
    if (gp.indices >= 0) {
      const auto values = reader_.read(gp.indices);  // validated: each below `count`
      indices.resize(values.size());
      for (size_t i = 0; i < values.size(); ++i) indices[i] = uint32_t(values[i]);
    } else {
      indices.resize(count);
      for (size_t i = 0; i < count; ++i) indices[i] = uint32_t(i);
    }
    prim->indices = toTriangleList(indices, mode);
    prim->material = gp.material;
    if (prim->normals.empty()) flatNormals(prim);
    return true;
  }

  static std::vector<uint32_t> toTriangleList(const std::vector<uint32_t>& in, int mode) {
    std::vector<uint32_t> out;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      out.assign(in.begin(), in.begin() + long(in.size() / 3 * 3));
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 2; i < in.size(); ++i) {
        if (i % 2 == 0) out.insert(out.end(), {in[i - 2], in[i - 1], in[i]});
        else out.insert(out.end(), {in[i - 1], in[i - 2], in[i]});
      }
    } else {
      for (size_t i = 2; i < in.size(); ++i) out.insert(out.end(), {in[0], in[i - 1], in[i]});
    }
    return out;
  }

  // glTF: a primitive without NORMAL gets flat normals; unweld the vertices.
  static void flatNormals(Primitive* p) {
    Primitive flat;
    flat.material = p->material;
    flat.path = p->path;
    for (size_t t = 0; t + 2 < p->indices.size(); t += 3) {
      const uint32_t i[3] = {p->indices[t], p->indices[t + 1], p->indices[t + 2]};
      glm::vec3 n = glm::cross(p->positions[i[1]] - p->positions[i[0]], p->positions[i[2]] - p->positions[i[0]]);
      const float len = glm::length(n);
      n = len > 0.0f ? n / len : glm::vec3(0, 0, 1);
      for (uint32_t k : i) {
        flat.indices.push_back(uint32_t(flat.positions.size()));
        flat.positions.push_back(p->positions[k]);
        flat.normals.push_back(n);
        if (p->hasTexcoords()) flat.texcoords0.push_back(p->texcoords0[k]);
        if (!p->texcoords1.empty()) flat.texcoords1.push_back(p->texcoords1[k]);
        if (p->hasTangents()) flat.tangents.push_back(p->tangents[k]);
        if (p->hasColors()) flat.colors0.push_back(p->colors0[k]);
      }
    }
    *p = std::move(flat);
  }

  void buildEnvironment() {
    if (opt_.env == "none") {
      s_->env_kind = EnvKind::None;
      return;
    }
    if (!opt_.env.empty()) {
      // A batch decodes a shared --env once (loader/environment/env_cache.h).
      const std::string key = opt_.env_cache ? EnvironmentCache::keyOf(opt_.env, opt_.env_size) : "";
      if (const Environment* kept = opt_.env_cache ? opt_.env_cache->find(key) : nullptr) {
        s_->environment = *kept;
        s_->env_kind = EnvKind::Cube;
        return;
      }
      Environment env;
      std::string err;
      std::error_code ec;
      // Reading --env is all image decoding (files, panorama resampling): timed as such.
      const auto t0 = std::chrono::steady_clock::now();
      struct DecodeTimer {
        Scene* s;
        std::chrono::steady_clock::time_point t0;
        ~DecodeTimer() { s->decode_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(); }
      } timer{s_, t0};
      if (fs::is_regular_file(opt_.env, ec)) {
        if (!isPanoramaPath(opt_.env))
          fail("--env", opt_.env + ": neither a folder of six cube faces nor a panorama (.hdr, .exr, .png, .jpg)");
        if (!loadPanoramaEnvironment(opt_.env, opt_.env_size, &env, &err)) fail("--env", err);
      } else if (!loadEnvironmentFolder(opt_.env, &env, &err)) {
        fail("--env", err);
      } else if (opt_.env_size > 0 && opt_.env_size != env.faces[0].width) {
        // --env-size for a folder too: its faces resampled once, in linear light.
        env.faces = resampleFaces(env.faces, opt_.env_size);
      }
      if (opt_.env_cache) {
        opt_.env_cache->put(key, env);
        env.key = key;
      }
      s_->environment = std::move(env);
      s_->env_kind = EnvKind::Cube;
      return;
    }
    if (v_.ibl_light < 0) return;
    // validateModel checked every field of the light and the faces' sizes, and hands the
    // values over (detail::CheckedLight): the light's JSON is not read again here.
    const CheckedLight& light = v_.light;
    const std::string& lpath = light.path;
    Environment env;
    env.source = lpath;
    env.rotation = light.rotation;
    env.intensity = light.intensity;
    env.irradiance_sh = light.irradiance;
    const int size = light.size;
    // Mip 0 is the mirror environment, all the worksheet path reads.
    std::vector<DecodeJob> faces;
    for (int f = 0; f < 6; ++f) faces.emplace_back(light.faces[0][size_t(f)], &env.faces[size_t(f)]);
    decodeAll(&faces);
    for (int f = 0; f < 6; ++f) {
      const int image = light.faces[0][size_t(f)];
      if (env.faces[size_t(f)].width != size || env.faces[size_t(f)].height != size)
        fail(idx("images", size_t(image)), "face is " + std::to_string(env.faces[size_t(f)].width) + "x" +
                                               std::to_string(env.faces[size_t(f)].height) +
                                               ", specularImageSize says " + std::to_string(size));
    }
    std::string err;
    if (!prepareEnvironmentFaces(&env, lpath, &err)) fail(lpath + ".specularImages[0]", err);
    // The light's own prefiltered mips: for --roughness, and for the pbr model's specular light.
    if ((opt_.env_mips || v_.any_pbr) && light.faces.size() > 1) loadLightMips(light, &env);
    s_->environment = std::move(env);
    s_->env_kind = EnvKind::Cube;
  }

  // The light's own prefiltered mips for --roughness: level i is specularImages[i]. A mip
  // that is unreadable or of the wrong size drops them all with a warning; the tool then
  // prefilters a chain of its own (loader/environment/prefilter.h).
  void loadLightMips(const CheckedLight& light, Environment* env) {
    const int size = light.size;
    std::vector<std::array<Image, 6>> levels(1, env->faces);
    for (int mip = 1; mip < int(light.faces.size()) && (size >> mip) >= 1; ++mip) {
      const std::string mpath = light.path + ".specularImages[" + std::to_string(mip) + "]";
      Environment level;
      for (int f = 0; f < 6; ++f) {
        const int image = light.faces[size_t(mip)][size_t(f)];
        std::string err;
        Image& face = level.faces[size_t(f)];
        // validateModel probed every image: one that failed its probe or the pixels
        // limit has no size there and is never decoded.
        if (v_.image_sizes[size_t(image)].first == 0) {
          warn(mpath, "images[" + std::to_string(image) + "] is unreadable or over a limit; the mips are prefiltered instead");
          return;
        }
        if (!decodeImage(m_.images[size_t(image)].image, idx("images", size_t(image)), &face, &err, opt_.limits.pixels) ||
            face.width != (size >> mip) || face.height != (size >> mip)) {
          warn(mpath, err.empty() ? "a face is not " + std::to_string(size >> mip) + " pixels square; the mips are prefiltered instead"
                                  : err + "; the mips are prefiltered instead");
          return;
        }
      }
      std::string err;
      if (!prepareEnvironmentFaces(&level, mpath, &err)) {
        warn(mpath, err + "; the mips are prefiltered instead");
        return;
      }
      levels.push_back(std::move(level.faces));
    }
    if (levels.size() > 1) env->rough_levels = std::move(levels);
  }

  // One image to decode into `out`, halved `halvings` times by `filter`.
  struct DecodeJob {
    DecodeJob(int image_, Image* out_, int halvings_ = 0, MipFilter filter_ = MipFilter::Linear, ChannelRun keep_ = {})
        : image(image_), out(out_), halvings(halvings_), filter(filter_), keep(keep_) {}
    int image;
    Image* out;
    int halvings;
    MipFilter filter;
    ChannelRun keep;  // the channels kept of an RGB(A) image (Image::first_channel)
    bool ok = false;
    std::string err;
  };

  // The UV-generated tangents of every primitive whose material has a normal map (the frame
  // the plan may choose for it, docs/technique.md).
  void generateTangents() {
    for (Mesh& mesh : s_->meshes)
      for (Primitive& prim : mesh.primitives)
        if (prim.material >= 0 && s_->materials[size_t(prim.material)].normal_texture.present())
          prim.uv_tangents = generateUvTangents(prim, s_->materials[size_t(prim.material)].normal_texture.texcoord);
  }

  // Decodes the jobs on up to one thread per core (the decoders keep no shared state; the
  // modules open once, thread-safely), the largest images first; then the first job that
  // failed, in the order given, is the failure, as when they were decoded one by one.
  // `alongside`, when given, runs on this thread first, while the other threads decode (it
  // must not touch the images).
  void decodeAll(std::vector<DecodeJob>* jobs, const std::function<void()>& alongside = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<size_t> order(jobs->size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    auto pixels = [&](size_t k) {
      const auto& sz = v_.image_sizes[size_t((*jobs)[k].image)];
      return uint64_t(sz.first) * uint64_t(sz.second);
    };
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return pixels(a) > pixels(b); });
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t k; (k = next.fetch_add(1)) < order.size();) {
        DecodeJob& j = (*jobs)[order[k]];
        try {
          j.ok = decodeImageReduced(m_.images[size_t(j.image)].image, "", j.halvings, j.filter, j.out, &j.err,
                                    opt_.limits.pixels, j.keep);
        } catch (const std::bad_alloc&) {
          j.ok = false;
          j.err = "out of memory";
        }
      }
    };
    const size_t threads = std::min<size_t>(order.size(), std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (size_t t = 1; t < threads; ++t) {
      try {
        pool.emplace_back(work);
      } catch (const std::system_error&) {
        break;  // no more threads: the ones there (and this one) decode the rest
      }
    }
    std::exception_ptr failed;
    if (alongside) {
      try {
        alongside();
      } catch (...) {
        failed = std::current_exception();  // rethrown once the other threads are joined
      }
    }
    if (!failed) work();
    else next = order.size();
    for (std::thread& t : pool) t.join();
    if (failed) std::rethrow_exception(failed);
    s_->decode_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (DecodeJob& j : *jobs) {
      if (!j.ok) fail(idx("images", size_t(j.image)), j.err);
      j.out->level = j.halvings;
      ++s_->decoded_images;
    }
  }

  void decodeUsedImages() {
    // The same set validateModel probed and counted against the limits.
    const std::vector<bool>& used = v_.image_used;
    std::vector<DecodeJob> jobs;
    for (size_t i = 0; i < used.size(); ++i) {
      if (!used[i]) continue;
      // Halved as the renderer makes its mipmaps: sRGB colour in linear light, normal maps
      // renormalised.
      bool normal = false;
      for (const Material& mat : s_->materials) normal = normal || mat.normal_texture.image == int(i);
      const MipFilter filter = image_srgb_[i] ? MipFilter::SrgbColor : normal ? MipFilter::NormalMap
                                                                              : MipFilter::Linear;
      // The channels any material reads, over every material (the window can switch to any
      // shading).
      const ChannelRun run = channelsRead(s_->materials, int(i));
      jobs.emplace_back(int(i), &s_->images[i], i < levels_.size() ? std::max(0, levels_[i]) : 0, filter, run);
    }
    // The tangents are made while the images decode: neither reads what the other writes.
    decodeAll(&jobs, [this] { generateTangents(); });
    for (const DecodeJob& j : jobs) s_->images[size_t(j.image)].srgb = image_srgb_[size_t(j.image)];
  }

  const tinygltf::Model& m_;
  const detail::Validation& v_;
  const LoadOptions& opt_;
  Scene* s_;
  detail::AccessorReader reader_;
  int scene_index_ = -1;
  std::vector<int> mesh_loaded_;
  std::string points_or_lines_;
  std::vector<bool> image_srgb_;
  std::vector<int> levels_;  // LoadOptions::image_levels' answer
};

bool prepareEnvironmentFaces(Environment* env, const std::string& what, std::string* err) {
  const int size = env->faces[0].width;
  static const char* kNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (size_t f = 0; f < 6; ++f) {
    Image& img = env->faces[f];
    if (img.width != img.height || img.width != size || size <= 0) {
      *err = what + ": face " + kNames[f] + " is " + std::to_string(img.width) + "x" +
             std::to_string(img.height) + "; faces must be square and of one size";
      return false;
    }
    if (img.channels == 4 && !img.isFloat()) {
      // RGBD (Babylon.js): radiance = pow(rgb, 2.2) / a; a = 0 gives 0.
      std::vector<float> rgb(size_t(size) * size_t(size) * 3);
      for (size_t p = 0; p < size_t(size) * size_t(size); ++p) {
        const float a = img.pixels8[4 * p + 3] / 255.0f;
        for (int c = 0; c < 3; ++c)
          rgb[3 * p + size_t(c)] = a > 0.0f ? std::pow(img.pixels8[4 * p + size_t(c)] / 255.0f, 2.2f) / a : 0.0f;
      }
      img.pixels8.clear();
      img.pixelsf = std::move(rgb);
      img.channels = 3;
      img.srgb = false;
    } else if (!img.isFloat()) {
      if (img.channels < 3) {
        std::vector<uint8_t> rgb(size_t(size) * size_t(size) * 3);
        for (size_t p = 0; p < size_t(size) * size_t(size); ++p)
          for (int c = 0; c < 3; ++c) rgb[3 * p + size_t(c)] = img.pixels8[p * size_t(img.channels)];
        img.pixels8 = std::move(rgb);
        img.channels = 3;
      }
      img.srgb = true;
    } else if (img.channels != 3) {
      std::vector<float> rgb(size_t(size) * size_t(size) * 3);
      for (size_t p = 0; p < size_t(size) * size_t(size); ++p)
        for (int c = 0; c < 3; ++c)
          rgb[3 * p + size_t(c)] = img.pixelsf[p * size_t(img.channels) + size_t(std::min(c, img.channels - 1))];
      img.pixelsf = std::move(rgb);
      img.channels = 3;
    }
  }
  return true;
}

bool loadEnvironmentFolder(const std::string& dir, Environment* env, std::string* err) {
  static const char* kShort[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  static const char* kLong[6] = {"posx", "negx", "posy", "negy", "posz", "negz"};
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    *err = dir + ": not a folder of six cube faces";
    return false;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  env->source = dir;
  for (size_t f = 0; f < 6; ++f) {
    fs::path found;
    for (const auto& p : files) {
      const std::string ext = lowerExtension(p);
      if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".hdr" && ext != ".exr") continue;
      const std::string stem = p.stem().string();
      for (const char* token : {kShort[f], kLong[f]}) {
        const std::string t = token;
        const bool match = stem == t || (stem.size() > t.size() &&
                                         stem.compare(stem.size() - t.size(), t.size(), t) == 0 &&
                                         (stem[stem.size() - t.size() - 1] == '_' ||
                                          stem[stem.size() - t.size() - 1] == '-'));
        if (match && found.empty()) found = p;
      }
    }
    if (found.empty()) {
      *err = dir + ": no face " + kShort[f] + " (expected " + kShort[f] + ".png or " + kLong[f] +
             ".jpg, or a name ending in _" + kShort[f] + ")";
      return false;
    }
    if (!readImageFile(found.string(), &env->faces[f], err)) return false;
  }
  return prepareEnvironmentFaces(env, dir, err);
}

namespace detail {

void prescan(const std::vector<unsigned char>& bytes) {
  // Before tinygltf: its parser recurses per nesting level and trusts GLB lengths.
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    checkGlbContainer(bytes);
    return;
  }
  size_t i = 0;
  while (i < bytes.size() && std::isspace(bytes[i])) ++i;
  if (i == bytes.size() || bytes[i] != '{') fail("", "not a glTF file (neither JSON nor GLB)");
  checkJsonDepth(bytes.data(), bytes.size(), "");
  checkRequiredExtensions(bytes.data(), bytes.size());
}

}  // namespace detail

namespace {

// tinygltf's own message, first line, when nothing better is known.
std::string firstLine(const std::string& err) {
  const std::string line = err.substr(0, err.find('\n'));
  return line.empty() ? "cannot parse the file" : line;
}

// When a buffer's URI was refused, the message names the buffer: tinygltf stops at the
// first buffer it cannot load, so the buffers parsed so far give its index.
std::string refusedBufferMessage(const tinygltf::Model& model, const detail::FsConfine& confine) {
  if (confine.refusals.empty()) return "";
  const auto& [uri, reason] = *confine.refusals.begin();
  return idx("buffers", model.buffers.size()) + ".uri: cannot read buffer file '" + detail::printable(uri) + "': it " + reason;
}

}  // namespace

namespace {

// Everything after the file read: `path` names the file in messages, `base` is the folder
// URIs resolve in (canonical), `memory` (optional) replaces that folder's files.
bool loadBytes(const std::string& path, const std::vector<unsigned char>& bytes, const std::string& base,
               const MemoryFiles* memory, const LoadOptions& options, Scene* scene, LoadError* error) {
  if (bytes.size() > std::numeric_limits<uint32_t>::max()) {
    // tinygltf takes the size as an unsigned int; a GLB cannot be larger either.
    *error = {LoadStatus::Input, path + ": the file is over 4 GB, more than a glTF file can hold"};
    return false;
  }
  // EXT_meshopt_compression fallback buffers become empty before tinygltf reads buffers, so
  // that their files (or the GLB chunk they stand in for) are never read (compressed.h).
  std::vector<unsigned char> rewritten;
  detail::FallbackBuffers fallbacks;
  try {
    detail::prescan(bytes);
    detail::prepareCompressedJson(bytes, &rewritten, &fallbacks);
  } catch (const Failure& f) {
    *error = {f.status, path + ": " + (f.path.empty() ? "" : f.path + ": ") + f.message};
    return false;
  }
  const std::vector<unsigned char>& input = rewritten.empty() ? bytes : rewritten;
  const bool glb = input.size() >= 4 && std::memcmp(input.data(), "glTF", 4) == 0;
  detail::FsConfine confine;
  confine.base = base;
  confine.memory = memory;
  confine.max_file_bytes = options.limits.buffer_bytes;
  tinygltf::TinyGLTF gltf;
  tinygltf::Model model;
  HookContext hook;
  hook.model = &model;
  gltf.SetImageLoader(keepImageBytes, &hook);
  gltf.SetFsCallbacks(detail::confinedCallbacks(&confine));
  std::string err, warn;
  bool ok = false;
  try {
    ok = glb ? gltf.LoadBinaryFromMemory(&model, &err, &warn, input.data(), unsigned(input.size()),
                                         confine.base)
             : gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(input.data()),
                                        unsigned(input.size()), confine.base);
  } catch (const std::exception& e) {
    // tinygltf 2.7 throws from inside its parser on some inputs (vector::at on an
    // empty data: image, std::bad_alloc); the input is refused, never the process.
    ok = false;
    err = std::string("the parser failed (") + e.what() + ")";
  }
  if (!ok) {
    std::string refused = refusedBufferMessage(model, confine);
    *error = {LoadStatus::Input, path + ": " + (refused.empty() ? firstLine(err) : refused)};
    return false;
  }
  bool empty = true;
  try {
    detail::ValidationInput in;
    in.options = &options;
    in.image_problems = &hook.problems;
    in.uri_refusals = &confine.refusals;
    in.streams = &scene->decoded_streams;
    in.predecoded_bytes = detail::decodeCompressed(&model, fallbacks, options, &scene->decoded_streams, &scene->warnings);
    const detail::Validation v = detail::validateModel(model, in, &scene->warnings);
    SceneBuilder builder(model, v, options, scene);
    builder.build();
    empty = worldBoundingSphere(*scene).empty;
    if (empty && !builder.pointsOrLines().empty())
      fail(builder.pointsOrLines(), "the scene has only points and lines, which the tool does not draw",
           LoadStatus::Unsupported);
  } catch (const Failure& f) {
    *error = {f.status, path + ": " + f.path + ": " + f.message};
    return false;
  }
  if (empty) {
    *error = {LoadStatus::Input, path + ": scenes: the scene has no mesh to render"};
    return false;
  }
  return true;
}

}  // namespace

bool loadScene(const std::string& path, const LoadOptions& options, Scene* scene, LoadError* error) {
  *scene = Scene();
  scene->file = path;
  std::vector<unsigned char> bytes;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    *error = {LoadStatus::Input, path + ": no such file"};
    return false;
  }
  if (!fs::is_regular_file(path, ec)) {
    *error = {LoadStatus::Input, path + ": not a regular file"};
    return false;
  }
  std::string read_err;
  if (!detail::readRegularFile(path, options.limits.file_bytes, "file", &bytes, &read_err)) {
    *error = {LoadStatus::Input, read_err};
    return false;
  }
  // The canonical folder: URIs are confined to it by prefix after resolving links.
  const fs::path base = fs::weakly_canonical(fs::absolute(path, ec), ec).parent_path();
  return loadBytes(path, bytes, base.string(), nullptr, options, scene, error);
}

bool loadSceneFromMemory(const std::string& name, const std::vector<unsigned char>& bytes, const MemoryFiles& files,
                         const LoadOptions& options, Scene* scene, LoadError* error) {
  *scene = Scene();
  scene->file = name;
  if (uint64_t(bytes.size()) > options.limits.file_bytes) {
    *error = {LoadStatus::Input, name + ": the file is " + std::to_string(bytes.size()) +
                                     " bytes, over the file limit (raise it with --limit file=MB)"};
    return false;
  }
  return loadBytes(name, bytes, "/memory", &files, options, scene, error);
}

BoundingSphere worldBoundingSphere(const Scene& scene) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  bool any = false;
  for (const auto& inst : scene.instances)
    for (const auto& p : scene.meshes[size_t(inst.mesh)].primitives)
      for (const auto& v : p.positions) {
        const glm::dvec3 w = glm::dvec3(inst.world * glm::dvec4(glm::dvec3(v), 1.0));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
        any = true;
      }
  BoundingSphere s;
  if (!any) return s;
  s.empty = false;
  s.min = lo;
  s.max = hi;
  s.center = 0.5 * (lo + hi);
  for (const auto& inst : scene.instances)
    for (const auto& p : scene.meshes[size_t(inst.mesh)].primitives)
      for (const auto& v : p.positions) {
        const glm::dvec3 w = glm::dvec3(inst.world * glm::dvec4(glm::dvec3(v), 1.0));
        s.radius = std::max(s.radius, glm::length(w - s.center));
      }
  return s;
}

}  // namespace gp
