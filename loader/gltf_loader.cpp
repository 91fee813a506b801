#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "image.h"
#include "loader.h"

namespace gp {
namespace fs = std::filesystem;
namespace {

constexpr const char* kIbl = "EXT_lights_image_based";

// Thrown inside the loader only; loadScene turns it into a LoadError.
struct Failure {
  LoadStatus status;
  std::string path;     // glTF path of the object
  std::string message;  // what is wrong
};

[[noreturn]] void fail(std::string path, std::string message,
                       LoadStatus status = LoadStatus::Input) {
  throw Failure{status, std::move(path), std::move(message)};
}

std::string idx(const char* array, size_t i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

// Encoded bytes of each image, kept by the image hook while tinygltf parses;
// decoding waits until the scene is validated and known to use the image.
struct HookContext {
  tinygltf::Model* model = nullptr;
  std::vector<std::string> problems;  // per image index, "" when fine
};

bool keepImageBytes(tinygltf::Image* image, const int image_idx, std::string*, std::string*,
                    int, int, const unsigned char* bytes, int size, void* user) {
  auto* ctx = static_cast<HookContext*>(user);
  if (ctx->problems.size() <= size_t(image_idx)) ctx->problems.resize(size_t(image_idx) + 1);
  image->width = image->height = -1;
  image->image.clear();
  if (image->bufferView >= 0) {
    // tinygltf hands over &buffer.data[byteOffset] with byteLength unchecked.
    const auto& views = ctx->model->bufferViews;
    if (size_t(image->bufferView) >= views.size()) {
      ctx->problems[size_t(image_idx)] = "bufferView index out of range";
      return true;
    }
    const auto& view = views[size_t(image->bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= ctx->model->buffers.size()) {
      ctx->problems[size_t(image_idx)] = "bufferView's buffer index out of range";
      return true;
    }
    const size_t buffer_size = ctx->model->buffers[size_t(view.buffer)].data.size();
    if (view.byteOffset > buffer_size || view.byteLength > buffer_size - view.byteOffset) {
      ctx->problems[size_t(image_idx)] = "bufferView does not fit in its buffer";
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

bool readFileBytes(const std::string& path, std::vector<unsigned char>* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) return false;
  in.seekg(0);
  out->resize(size_t(size));
  return size == 0 || bool(in.read(reinterpret_cast<char*>(out->data()), size));
}

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

int componentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

double readComponent(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      uint8_t v = *p;
      return normalized ? double(v) / 255.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(double(v) / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? double(v) / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? double(v) / 4294967295.0 : double(v);
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return double(v);
    }
  }
}

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& m, Scene* s) : m_(m), s_(s) {}

  // Reads accessor `index` as `count` x `comps` doubles, bounds-checked with
  // overflow-safe arithmetic. `what` is the glTF path that refers to it.
  std::vector<double> readAccessor(int index, const std::string& what, int comps) {
    if (index < 0 || size_t(index) >= m_.accessors.size())
      fail(what, "accessor index " + std::to_string(index) + " is out of range");
    const auto& a = m_.accessors[size_t(index)];
    const std::string apath = idx("accessors", size_t(index));
    const int n = componentCount(a.type);
    const int csize = componentSize(a.componentType);
    if (n == 0) fail(apath + ".type", "unknown accessor type");
    if (csize == 0) fail(apath + ".componentType", "unsupported component type " +
                                                       std::to_string(a.componentType));
    if (n != comps)
      fail(apath + ".type", "expected " + std::to_string(comps) + " components for " + what +
                                ", found " + std::to_string(n));
    if (a.count > (size_t(1) << 28)) fail(apath + ".count", "count is too large");
    std::vector<double> out(a.count * size_t(n), 0.0);
    const uint64_t elem = uint64_t(n) * uint64_t(csize);
    if (a.bufferView >= 0) {
      const unsigned char* base = viewData(a.bufferView, apath + ".bufferView");
      const auto& view = m_.bufferViews[size_t(a.bufferView)];
      const uint64_t stride = view.byteStride ? uint64_t(view.byteStride) : elem;
      if (stride < elem)
        fail(idx("bufferViews", size_t(a.bufferView)) + ".byteStride",
             "stride is smaller than the element size of " + apath);
      if (a.count > 0) {
        const uint64_t last = uint64_t(a.byteOffset) + stride * uint64_t(a.count - 1) + elem;
        if (uint64_t(a.byteOffset) > view.byteLength || last > view.byteLength)
          fail(apath + ".byteOffset", "accessor does not fit in its bufferView (needs " +
                                          std::to_string(last) + " bytes, bufferView has " +
                                          std::to_string(view.byteLength) + ")");
      }
      for (size_t i = 0; i < a.count; ++i) {
        const unsigned char* p = base + a.byteOffset + stride * i;
        for (int c = 0; c < n; ++c)
          out[i * size_t(n) + size_t(c)] =
              readComponent(p + size_t(c) * size_t(csize), a.componentType, a.normalized);
      }
    }
    if (a.sparse.isSparse) applySparse(a, apath, n, csize, &out);
    return out;
  }

  std::vector<uint32_t> readIndices(int index, const std::string& what, size_t vertex_count) {
    if (index < 0 || size_t(index) >= m_.accessors.size())
      fail(what, "accessor index " + std::to_string(index) + " is out of range");
    const int ct = m_.accessors[size_t(index)].componentType;
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(idx("accessors", size_t(index)) + ".componentType",
           "indices must be unsigned byte, short or int");
    const auto values = readAccessor(index, what, 1);
    std::vector<uint32_t> out(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
      if (values[i] >= double(vertex_count))
        fail(idx("accessors", size_t(index)),
             "index " + std::to_string(uint64_t(values[i])) + " at position " +
                 std::to_string(i) + " is not below the vertex count " +
                 std::to_string(vertex_count));
      out[i] = uint32_t(values[i]);
    }
    return out;
  }

 private:
  const unsigned char* viewData(int view_index, const std::string& what) {
    if (view_index < 0 || size_t(view_index) >= m_.bufferViews.size())
      fail(what, "bufferView index " + std::to_string(view_index) + " is out of range");
    const auto& view = m_.bufferViews[size_t(view_index)];
    const std::string vpath = idx("bufferViews", size_t(view_index));
    if (view.buffer < 0 || size_t(view.buffer) >= m_.buffers.size())
      fail(vpath + ".buffer", "buffer index " + std::to_string(view.buffer) + " is out of range");
    const auto& buf = m_.buffers[size_t(view.buffer)];
    if (view.byteOffset > buf.data.size() || view.byteLength > buf.data.size() - view.byteOffset)
      fail(vpath + ".byteLength", "bufferView does not fit in buffers[" +
                                      std::to_string(view.buffer) + "] (" +
                                      std::to_string(buf.data.size()) + " bytes)");
    return buf.data.data() + view.byteOffset;
  }

  void applySparse(const tinygltf::Accessor& a, const std::string& apath, int n, int csize,
                   std::vector<double>* out) {
    const auto& sp = a.sparse;
    const std::string spath = apath + ".sparse";
    if (sp.count < 0 || size_t(sp.count) > a.count) fail(spath + ".count", "sparse count is out of range");
    const int ict = sp.indices.componentType;
    const int isize = componentSize(ict);
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(spath + ".indices.componentType", "sparse indices must be unsigned");
    const unsigned char* ib = viewData(sp.indices.bufferView, spath + ".indices.bufferView");
    const unsigned char* vb = viewData(sp.values.bufferView, spath + ".values.bufferView");
    const auto& iv = m_.bufferViews[size_t(sp.indices.bufferView)];
    const auto& vv = m_.bufferViews[size_t(sp.values.bufferView)];
    const uint64_t count = uint64_t(sp.count);
    if (sp.indices.byteOffset < 0 ||
        uint64_t(sp.indices.byteOffset) + count * uint64_t(isize) > iv.byteLength)
      fail(spath + ".indices.byteOffset", "sparse indices do not fit in their bufferView");
    const uint64_t elem = uint64_t(n) * uint64_t(csize);
    if (sp.values.byteOffset < 0 || uint64_t(sp.values.byteOffset) + count * elem > vv.byteLength)
      fail(spath + ".values.byteOffset", "sparse values do not fit in their bufferView");
    for (uint64_t i = 0; i < count; ++i) {
      const double target = readComponent(ib + sp.indices.byteOffset + i * uint64_t(isize), ict, false);
      if (target >= double(a.count)) fail(spath + ".indices", "sparse index is out of range");
      const unsigned char* p = vb + sp.values.byteOffset + i * elem;
      for (int c = 0; c < n; ++c)
        (*out)[size_t(target) * size_t(n) + size_t(c)] =
            readComponent(p + size_t(c) * size_t(csize), a.componentType, a.normalized);
    }
  }

  const tinygltf::Model& m_;
  [[maybe_unused]] Scene* s_;
};

bool finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

glm::dmat4 localMatrix(const tinygltf::Node& node, const std::string& path) {
  if (node.matrix.size() == 16) {
    glm::dmat4 m;
    for (int i = 0; i < 16; ++i) {
      if (!std::isfinite(node.matrix[size_t(i)])) fail(path + ".matrix", "matrix is not finite");
      m[i / 4][i % 4] = node.matrix[size_t(i)];
    }
    return m;
  }
  glm::dmat4 m(1.0);
  if (!node.matrix.empty()) fail(path + ".matrix", "matrix must have 16 numbers");
  auto check = [&](const std::vector<double>& v, size_t n, const char* name) {
    if (v.empty()) return false;
    if (v.size() != n) fail(path + "." + name, std::string(name) + " has the wrong length");
    if (!finite(v)) fail(path + "." + name, std::string(name) + " is not finite");
    return true;
  };
  if (check(node.translation, 3, "translation"))
    m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  if (check(node.rotation, 4, "rotation"))
    m = m * glm::mat4_cast(glm::normalize(
                glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])));
  if (check(node.scale, 3, "scale"))
    m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

const tinygltf::Value* member(const tinygltf::Value& v, const char* key) {
  if (!v.IsObject() || !v.Has(key)) return nullptr;
  return &v.Get(key);
}

}  // namespace

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& m, const HookContext& hook, const std::string& file,
               const LoadOptions& opt, Scene* s)
      : m_(m), hook_(hook), file_(file), opt_(opt), s_(s), reader_(m, s) {}

  void build() {
    for (const auto& e : m_.extensionsUsed) s_->extensions_used.push_back(e);
    for (const auto& e : m_.extensionsRequired) {
      s_->extensions_required.push_back(e);
      if (e != kIbl)
        fail("extensionsRequired", "required extension " + e + " is not supported",
             LoadStatus::Unsupported);
    }
    s_->images.resize(m_.images.size());
    buildMaterials();
    buildCameras();
    buildNodes();
    buildEnvironment();
    decodeUsedImages();
  }

 private:
  void warn(const std::string& path, const std::string& what) {
    s_->warnings.push_back(path + ": " + what);
  }

  TextureRef textureRef(int texture, int texcoord, const std::string& path, bool srgb) {
    TextureRef ref;
    if (texture < 0) return ref;
    if (size_t(texture) >= m_.textures.size())
      fail(path + ".index", "texture index " + std::to_string(texture) + " is out of range");
    const auto& t = m_.textures[size_t(texture)];
    const std::string tpath = idx("textures", size_t(texture));
    if (t.source < 0 || size_t(t.source) >= m_.images.size())
      fail(tpath + ".source", "image index " + std::to_string(t.source) + " is out of range");
    if (texcoord != 0) {
      warn(path + ".texCoord", "only TEXCOORD_0 is read; the texture is ignored");
      return ref;
    }
    ref.image = t.source;
    ref.texcoord = texcoord;
    if (t.sampler >= 0) {
      if (size_t(t.sampler) >= m_.samplers.size())
        fail(tpath + ".sampler", "sampler index " + std::to_string(t.sampler) + " is out of range");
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
      if (pbr.baseColorFactor.size() == 4 && finite(pbr.baseColorFactor))
        mat.base_color_factor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                          pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
      mat.metallic_factor = float(pbr.metallicFactor);
      mat.roughness_factor = float(pbr.roughnessFactor);
      mat.base_color_texture = textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                          path + ".pbrMetallicRoughness.baseColorTexture", true);
      mat.normal_texture = textureRef(gm.normalTexture.index, gm.normalTexture.texCoord,
                                      path + ".normalTexture", false);
      mat.normal_scale = std::isfinite(gm.normalTexture.scale) ? float(gm.normalTexture.scale) : 1.0f;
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
        if (!(p.yfov > 0.0 && p.yfov < M_PI) || !std::isfinite(p.yfov))
          fail(path + ".perspective.yfov", "yfov must be in (0, pi)");
        if (!(p.znear > 0.0) || !std::isfinite(p.znear))
          fail(path + ".perspective.znear", "znear must be positive");
        if (p.zfar != 0.0 && !(p.zfar > p.znear && std::isfinite(p.zfar)))
          fail(path + ".perspective.zfar", "zfar must be greater than znear");
        c.type = Camera::Type::Perspective;
        c.yfov = p.yfov;
        c.znear = p.znear;
        c.zfar = p.zfar;
        c.aspect_ratio = p.aspectRatio;
      } else if (gc.type == "orthographic") {
        const auto& o = gc.orthographic;
        if (!(o.xmag != 0.0 && o.ymag != 0.0) || !std::isfinite(o.xmag) || !std::isfinite(o.ymag))
          fail(path + ".orthographic", "xmag and ymag must be non-zero");
        if (!(o.zfar > o.znear && o.znear >= 0.0) || !std::isfinite(o.zfar))
          fail(path + ".orthographic.zfar", "zfar must be greater than znear >= 0");
        c.type = Camera::Type::Orthographic;
        c.xmag = std::abs(o.xmag);
        c.ymag = std::abs(o.ymag);
        c.znear = o.znear;
        c.zfar = o.zfar;
      } else {
        fail(path + ".type", "unknown camera type '" + gc.type + "'");
      }
      s_->cameras.push_back(c);
    }
  }

  void buildNodes() {
    int scene_index = opt_.scene >= 0 ? opt_.scene : (m_.defaultScene >= 0 ? m_.defaultScene : 0);
    std::vector<int> roots;
    if (m_.scenes.empty()) {
      if (opt_.scene > 0) fail("scenes", "the file has no scenes; --scene " +
                                             std::to_string(opt_.scene) + " does not exist");
      std::vector<bool> has_parent(m_.nodes.size(), false);
      for (const auto& n : m_.nodes)
        for (int c : n.children)
          if (c >= 0 && size_t(c) < m_.nodes.size()) has_parent[size_t(c)] = true;
      for (size_t i = 0; i < m_.nodes.size(); ++i)
        if (!has_parent[i]) roots.push_back(int(i));
      warn("scenes", "the file has no scenes; its root nodes are rendered");
      scene_index_ = -1;
    } else {
      if (size_t(scene_index) >= m_.scenes.size())
        fail(opt_.scene >= 0 ? "scenes" : "scene",
             "scene " + std::to_string(scene_index) + " does not exist (the file has " +
                 std::to_string(m_.scenes.size()) + ")");
      roots = m_.scenes[size_t(scene_index)].nodes;
      scene_index_ = scene_index;
    }
    visited_.assign(m_.nodes.size(), false);
    mesh_loaded_.assign(m_.meshes.size(), -1);
    for (size_t i = 0; i < roots.size(); ++i)
      visit(roots[i], glm::dmat4(1.0),
            scene_index_ >= 0 ? idx("scenes", size_t(scene_index_)) + ".nodes[" + std::to_string(i) + "]"
                              : std::string("nodes"), 0);
  }

  void visit(int node_index, const glm::dmat4& parent, const std::string& ref, int depth) {
    if (node_index < 0 || size_t(node_index) >= m_.nodes.size())
      fail(ref, "node index " + std::to_string(node_index) + " is out of range");
    const std::string path = idx("nodes", size_t(node_index));
    if (visited_[size_t(node_index)])
      fail(path, "node is reached twice (a cycle, or more than one parent)");
    if (depth > 1000) fail(path, "node hierarchy is deeper than 1000 levels");
    visited_[size_t(node_index)] = true;
    const auto& node = m_.nodes[size_t(node_index)];
    const glm::dmat4 world = parent * localMatrix(node, path);
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= m_.meshes.size())
        fail(path + ".mesh", "mesh index " + std::to_string(node.mesh) + " is out of range");
      if (node.skin >= 0 || !node.weights.empty())
        warn(path, "skins and morph targets are shown in their bind pose");
      loadMesh(node.mesh);
      s_->instances.push_back({mesh_loaded_[size_t(node.mesh)], node_index, world});
    }
    if (node.camera >= 0) {
      if (size_t(node.camera) >= m_.cameras.size())
        fail(path + ".camera", "camera index " + std::to_string(node.camera) + " is out of range");
      const bool seen = std::any_of(s_->camera_instances.begin(), s_->camera_instances.end(),
                                    [&](const CameraInstance& c) { return c.camera == node.camera; });
      if (!seen) s_->camera_instances.push_back({node.camera, node_index, world});
    }
    for (size_t c = 0; c < node.children.size(); ++c)
      visit(node.children[c], world, path + ".children[" + std::to_string(c) + "]", depth + 1);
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
      return false;
    }
    prim->path = path;
    auto pos_it = gp.attributes.find("POSITION");
    if (pos_it == gp.attributes.end()) {
      warn(path + ".attributes", "primitive has no POSITION and is skipped");
      return false;
    }
    const std::string apath = path + ".attributes.";
    const auto pos = reader_.readAccessor(pos_it->second, apath + "POSITION", 3);
    if (!finite(pos)) fail(idx("accessors", size_t(pos_it->second)), "POSITION has a non-finite value");
    const size_t count = pos.size() / 3;
    prim->positions.resize(count);
    for (size_t i = 0; i < count; ++i) prim->positions[i] = glm::vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    auto attribute = [&](const char* name, int comps) -> std::vector<double> {
      auto it = gp.attributes.find(name);
      if (it == gp.attributes.end()) return {};
      auto v = reader_.readAccessor(it->second, apath + name, comps);
      if (v.size() / size_t(comps) != count)
        fail(idx("accessors", size_t(it->second)) + ".count",
             std::string(name) + " count differs from POSITION count " + std::to_string(count));
      if (!finite(v)) fail(idx("accessors", size_t(it->second)), std::string(name) + " has a non-finite value");
      return v;
    };
    const auto nrm = attribute("NORMAL", 3);
    const auto uv = attribute("TEXCOORD_0", 2);
    const auto tan = attribute("TANGENT", 4);
    if (!nrm.empty()) {
      prim->normals.resize(count);
      bool zero = false;
      for (size_t i = 0; i < count; ++i) {
        glm::vec3 n(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
        if (glm::length(n) < 1e-20f) zero = true;
        prim->normals[i] = n;
      }
      if (zero) warn(apath + "NORMAL", "has zero-length normals");
    }
    if (!uv.empty()) {
      prim->texcoords0.resize(count);
      for (size_t i = 0; i < count; ++i) prim->texcoords0[i] = glm::vec2(uv[2 * i], uv[2 * i + 1]);
    }
    if (!tan.empty()) {
      prim->tangents.resize(count);
      for (size_t i = 0; i < count; ++i)
        prim->tangents[i] = glm::vec4(tan[4 * i], tan[4 * i + 1], tan[4 * i + 2], tan[4 * i + 3]);
    }
    std::vector<uint32_t> indices;
    if (gp.indices >= 0) {
      indices = reader_.readIndices(gp.indices, path + ".indices", count);
    } else {
      indices.resize(count);
      for (size_t i = 0; i < count; ++i) indices[i] = uint32_t(i);
    }
    prim->indices = toTriangleList(indices, mode);
    if (gp.material >= 0) {
      if (size_t(gp.material) >= m_.materials.size())
        fail(path + ".material", "material index " + std::to_string(gp.material) + " is out of range");
      prim->material = gp.material;
    }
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
        if (p->hasTangents()) flat.tangents.push_back(p->tangents[k]);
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
      Environment env;
      std::string err;
      if (!loadEnvironmentFolder(opt_.env, &env, &err)) fail("--env", err);
      s_->environment = std::move(env);
      s_->env_kind = EnvKind::Cube;
      return;
    }
    if (scene_index_ < 0) return;
    const auto& sc = m_.scenes[size_t(scene_index_)];
    auto it = sc.extensions.find(kIbl);
    if (it == sc.extensions.end()) return;
    const std::string spath = idx("scenes", size_t(scene_index_)) + ".extensions." + kIbl;
    const auto* light_v = member(it->second, "light");
    if (!light_v || !light_v->IsInt()) fail(spath + ".light", "light must be an integer");
    const int light = light_v->GetNumberAsInt();
    auto root = m_.extensions.find(kIbl);
    const tinygltf::Value* lights = root == m_.extensions.end() ? nullptr : member(root->second, "lights");
    if (!lights || !lights->IsArray())
      fail(std::string("extensions.") + kIbl + ".lights", "the lights array is missing");
    if (light < 0 || size_t(light) >= lights->ArrayLen())
      fail(spath + ".light", "light index " + std::to_string(light) + " is out of range");
    const std::string lpath = std::string("extensions.") + kIbl + ".lights[" + std::to_string(light) + "]";
    const tinygltf::Value& l = lights->Get(light);
    Environment env;
    env.source = lpath;
    if (const auto* r = member(l, "rotation")) {
      if (!r->IsArray() || r->ArrayLen() != 4) fail(lpath + ".rotation", "rotation must have 4 numbers");
      double q[4];
      for (int k = 0; k < 4; ++k) {
        if (!r->Get(k).IsNumber()) fail(lpath + ".rotation", "rotation must have 4 numbers");
        q[k] = r->Get(k).GetNumberAsDouble();
      }
      const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!std::isfinite(len) || len == 0.0)
        fail(lpath + ".rotation", "rotation is zero or not finite");
      if (std::abs(len - 1.0) > 1e-6) warn(lpath + ".rotation", "rotation is not of unit length; normalised");
      env.rotation = glm::dquat(q[3] / len, q[0] / len, q[1] / len, q[2] / len);
    }
    if (const auto* in = member(l, "intensity")) {
      if (!in->IsNumber() || !(in->GetNumberAsDouble() >= 0.0) || !std::isfinite(in->GetNumberAsDouble()))
        fail(lpath + ".intensity", "intensity must be a finite number >= 0");
      env.intensity = float(in->GetNumberAsDouble());
    }
    if (const auto* sh = member(l, "irradianceCoefficients")) {
      bool ok = sh->IsArray() && sh->ArrayLen() == 9;
      for (size_t k = 0; ok && k < 9; ++k) {
        const auto& row = sh->Get(int(k));
        ok = row.IsArray() && row.ArrayLen() == 3;
        for (int c = 0; ok && c < 3; ++c) ok = row.Get(c).IsNumber() && std::isfinite(row.Get(c).GetNumberAsDouble());
      }
      if (!ok) fail(lpath + ".irradianceCoefficients", "must be 9 rows of 3 finite numbers");
    }
    const auto* size_v = member(l, "specularImageSize");
    if (!size_v || !size_v->IsInt()) fail(lpath + ".specularImageSize", "specularImageSize must be an integer");
    const int size = size_v->GetNumberAsInt();
    if (size <= 0 || (size & (size - 1)) != 0)
      fail(lpath + ".specularImageSize", "specularImageSize must be a power of two");
    const auto* mips = member(l, "specularImages");
    if (!mips || !mips->IsArray() || mips->ArrayLen() == 0)
      fail(lpath + ".specularImages", "specularImages must hold at least one mip level");
    for (size_t mip = 0; mip < mips->ArrayLen(); ++mip) {
      const auto& row = mips->Get(int(mip));
      const std::string mpath = lpath + ".specularImages[" + std::to_string(mip) + "]";
      if (!row.IsArray() || row.ArrayLen() != 6) fail(mpath, "each mip level needs 6 image indices");
      for (int f = 0; f < 6; ++f) {
        const auto& iv = row.Get(f);
        if (!iv.IsInt() || iv.GetNumberAsInt() < 0 || size_t(iv.GetNumberAsInt()) >= m_.images.size())
          fail(mpath + "[" + std::to_string(f) + "]", "image index is out of range");
      }
    }
    // Mip 0 is the mirror environment, all the worksheet path reads.
    const auto& row0 = mips->Get(0);
    for (int f = 0; f < 6; ++f) {
      const int image = row0.Get(f).GetNumberAsInt();
      const std::string fpath = lpath + ".specularImages[0][" + std::to_string(f) + "]";
      decodeInto(image, &env.faces[size_t(f)]);
      if (env.faces[size_t(f)].width != size || env.faces[size_t(f)].height != size)
        fail(idx("images", size_t(image)), "face is " + std::to_string(env.faces[size_t(f)].width) + "x" +
                                               std::to_string(env.faces[size_t(f)].height) +
                                               ", specularImageSize says " + std::to_string(size));
    }
    std::string err;
    if (!prepareEnvironmentFaces(&env, lpath, &err)) fail(lpath + ".specularImages[0]", err);
    s_->environment = std::move(env);
    s_->env_kind = EnvKind::Cube;
  }

  void decodeInto(int image, Image* out) {
    const std::string ipath = idx("images", size_t(image));
    if (size_t(image) < hook_.problems.size() && !hook_.problems[size_t(image)].empty())
      fail(ipath, hook_.problems[size_t(image)]);
    const auto& gi = m_.images[size_t(image)];
    if (gi.image.empty())
      fail(ipath + (gi.uri.empty() ? "" : ".uri"),
           gi.uri.empty() ? "image has no data" : "cannot read image file '" + gi.uri + "'");
    std::string err;
    if (!decodeImage(gi.image, ipath, out, &err)) fail(ipath, err.substr(ipath.size() + 2));
    ++s_->decoded_images;
  }

  void decodeUsedImages() {
    std::vector<bool> used(m_.images.size(), false);
    for (const auto& inst : s_->instances)
      for (const auto& p : s_->meshes[size_t(inst.mesh)].primitives) {
        if (p.material < 0) continue;
        const auto& mat = s_->materials[size_t(p.material)];
        if (opt_.decode_base_color && mat.base_color_texture.present()) used[size_t(mat.base_color_texture.image)] = true;
        if (opt_.decode_normal_maps && mat.normal_texture.present() && p.hasTexcoords())
          used[size_t(mat.normal_texture.image)] = true;
      }
    for (size_t i = 0; i < used.size(); ++i) {
      if (!used[i]) continue;
      decodeInto(int(i), &s_->images[i]);
      s_->images[i].srgb = image_srgb_[i];
    }
  }

  const tinygltf::Model& m_;
  const HookContext& hook_;
  const std::string& file_;
  const LoadOptions& opt_;
  Scene* s_;
  GltfReader reader_;
  int scene_index_ = -1;
  std::vector<bool> visited_;
  std::vector<int> mesh_loaded_;
  std::vector<bool> image_srgb_;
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
      std::string ext = p.extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") continue;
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

bool loadScene(const std::string& path, const LoadOptions& options, Scene* scene, LoadError* error) {
  *scene = Scene();
  scene->file = path;
  std::vector<unsigned char> bytes;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    *error = {LoadStatus::Input, path + ": no such file"};
    return false;
  }
  if (!fs::is_regular_file(path, ec) || !readFileBytes(path, &bytes)) {
    *error = {LoadStatus::Input, path + ": cannot read the file"};
    return false;
  }
  const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (!glb) {
    size_t i = 0;
    while (i < bytes.size() && std::isspace(bytes[i])) ++i;
    if (i == bytes.size() || bytes[i] != '{') {
      *error = {LoadStatus::Input, path + ": not a glTF file (neither JSON nor GLB)"};
      return false;
    }
  }
  const std::string base = fs::absolute(path, ec).parent_path().string();
  tinygltf::TinyGLTF gltf;
  tinygltf::Model model;
  HookContext hook;
  hook.model = &model;
  gltf.SetImageLoader(keepImageBytes, &hook);
  std::string err, warn;
  const bool ok = glb ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                  unsigned(bytes.size()), base)
                      : gltf.LoadASCIIFromString(&model, &err, &warn,
                                                 reinterpret_cast<const char*>(bytes.data()),
                                                 unsigned(bytes.size()), base);
  if (!ok) {
    std::string first = err.empty() ? "cannot parse the file" : err.substr(0, err.find('\n'));
    *error = {LoadStatus::Input, path + ": " + first};
    return false;
  }
  try {
    SceneBuilder(model, hook, path, options, scene).build();
  } catch (const Failure& f) {
    *error = {f.status, path + ": " + f.path + ": " + f.message};
    return false;
  }
  if (worldBoundingSphere(*scene).empty) {
    *error = {LoadStatus::Input, path + ": scenes: the scene has no mesh to render"};
    return false;
  }
  return true;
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
