#include "gltf/validate.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include <nlohmann/json.hpp>

#include "gltf/compressed.h"
#include "gltf/fs_confine.h"
#include "image/image.h"

namespace gp::detail {

void fail(std::string path, std::string message, LoadStatus status) {
  throw Failure{status, std::move(path), std::move(message)};
}

std::string idx(const char* array, size_t i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

namespace {

constexpr const char* kIbl = "EXT_lights_image_based";
constexpr const char* kQuantization = "KHR_mesh_quantization";
constexpr const char* kTextureTransform = "KHR_texture_transform";
constexpr const char* kUnlit = "KHR_materials_unlit";
constexpr const char* kEmissiveStrength = "KHR_materials_emissive_strength";

// The extensions the tool renders; any other is refused when required and ignored, with
// one warning, when only used.
bool implementedExtension(const std::string& e) {
  return e == kIbl || e == kQuantization || e == kTextureTransform || e == kUnlit || e == kMeshopt || e == kDraco ||
         e == kWebp || e == kEmissiveStrength;
}

// The material extensions of glTF's PBR family beyond emissive_strength and unlit: the
// metallic-roughness model is drawn without them (docs/pbr.md).
bool unmodelledMaterialExtension(const std::string& e) {
  return e.rfind("KHR_materials_", 0) == 0 && e != kUnlit && e != kEmissiveStrength;
}

// Why a required extension is refused: KHR_texture_basisu by name (no Debian package
// decodes Basis Universal), any other as not supported.
std::string refusedRequired(const std::string& e) {
  if (e == kBasisu)
    return "required extension " + e + " is not supported (KTX2 / Basis Universal textures: no Debian package decodes them)";
  if (unmodelledMaterialExtension(e))
    return "required extension " + e +
           " is not supported (the material model is glTF's metallic-roughness with "
           "KHR_materials_emissive_strength and KHR_materials_unlit only)";
  return "required extension " + e + " is not supported";
}

std::string str(uint64_t v) { return std::to_string(v); }
// A limit in the unit --limit takes it in, or in bytes when it is not whole megabytes.
std::string mb(uint64_t bytes) {
  return bytes % (uint64_t(1) << 20) == 0 ? std::to_string(bytes >> 20) + " MB" : std::to_string(bytes) + " bytes";
}

uint32_t le32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

double readComponent(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const uint8_t v = *p;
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

const char* componentName(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "byte";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "unsigned byte";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "unsigned short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "unsigned int";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "float";
    default: return "unknown";
  }
}

const tinygltf::Value* member(const tinygltf::Value& v, const char* key) {
  if (!v.IsObject() || !v.Has(key)) return nullptr;
  return &v.Get(key);
}

bool finiteNumber(const tinygltf::Value& v) {
  return v.IsNumber() && std::isfinite(v.GetNumberAsDouble());
}

}  // namespace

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

// ---------------------------------------------------------------- containers

void checkJsonDepth(const unsigned char* json, size_t size, const std::string& where) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < size; ++i) {
    const unsigned char c = json[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        fail(where, "JSON nesting is deeper than " + std::to_string(kMaxJsonDepth) +
                        " levels (at byte " + str(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

void checkRequiredExtensions(const unsigned char* json, size_t size) {
  // Depth is already bounded, so nlohmann's recursive parser is safe here; a parse
  // error is left for tinygltf to report in its words.
  const auto doc = nlohmann::json::parse(json, json + size, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return;
  auto it = doc.find("extensionsRequired");
  if (it == doc.end() || !it->is_array()) return;
  for (const auto& e : *it)
    if (e.is_string() && !implementedExtension(e.get<std::string>()))
      fail("extensionsRequired", refusedRequired(e.get<std::string>()), LoadStatus::Unsupported);
}

void checkGlbContainer(const std::vector<unsigned char>& b) {
  const uint64_t size = b.size();
  if (size < 20) fail("GLB header", "the file is " + str(size) + " bytes, shorter than a GLB header and JSON chunk header (20)");
  const uint32_t version = le32(&b[4]);
  const uint32_t length = le32(&b[8]);
  if (version != 2) fail("GLB header", "GLB version " + str(version) + " is not supported (only 2)", LoadStatus::Unsupported);
  if (length != size)
    fail("GLB header", "the header's length " + str(length) + " differs from the file size " + str(size));
  const uint64_t json_length = le32(&b[12]);
  if (le32(&b[16]) != 0x4E4F534Au) fail("GLB chunk 0", "the first chunk is not JSON");
  if (json_length == 0) fail("GLB chunk 0", "the JSON chunk is empty");
  const uint64_t json_end = 20 + json_length;  // 64-bit: no overflow
  if (json_end > size)
    fail("GLB chunk 0", "the JSON chunk's length " + str(json_length) + " runs past the end of the file (" + str(size) + " bytes)");
  checkJsonDepth(b.data() + 20, size_t(json_length), "GLB chunk 0");
  checkRequiredExtensions(b.data() + 20, size_t(json_length));
  if (json_end == size) return;
  if (json_end + 8 > size)
    fail("GLB chunk 1", "the file ends inside the second chunk's header");
  const uint64_t bin_length = le32(&b[size_t(json_end)]);
  const uint32_t bin_type = le32(&b[size_t(json_end) + 4]);
  if (bin_type != 0x004E4942u) fail("GLB chunk 1", "the second chunk is not BIN");
  if (json_end + 8 + bin_length > size)
    fail("GLB chunk 1", "the BIN chunk's length " + str(bin_length) + " runs past the end of the file (" + str(size) + " bytes)");
}

// ---------------------------------------------------------------- accessors

const unsigned char* AccessorReader::viewData(int view_index, const std::string& what) const {
  if (view_index < 0 || size_t(view_index) >= m_.bufferViews.size())
    fail(what, "bufferView index " + std::to_string(view_index) + " is out of range");
  const auto& view = m_.bufferViews[size_t(view_index)];
  if (view.buffer < 0 || size_t(view.buffer) >= m_.buffers.size())
    fail(idx("bufferViews", size_t(view_index)) + ".buffer", "buffer index is out of range");
  const auto& buf = m_.buffers[size_t(view.buffer)];
  if (view.byteOffset > buf.data.size() || view.byteLength > buf.data.size() - view.byteOffset)
    fail(idx("bufferViews", size_t(view_index)), "bufferView does not fit in its buffer");
  return buf.data.data() + view.byteOffset;
}

std::vector<double> AccessorReader::read(int index) const {
  const auto& a = m_.accessors[size_t(index)];
  const std::string apath = idx("accessors", size_t(index));
  const int n = componentCount(a.type);
  const int csize = componentSize(a.componentType);
  if (n == 0 || csize == 0) fail(apath, "accessor type is not valid");
  std::vector<double> out(a.count * size_t(n), 0.0);
  const uint64_t elem = uint64_t(n) * uint64_t(csize);
  if (a.bufferView >= 0) {
    const unsigned char* base = viewData(a.bufferView, apath + ".bufferView");
    const auto& view = m_.bufferViews[size_t(a.bufferView)];
    const uint64_t stride = view.byteStride ? uint64_t(view.byteStride) : elem;
    if (a.count > 0 &&
        (a.count > view.byteLength ||
         uint64_t(a.byteOffset) + stride * uint64_t(a.count - 1) + elem > view.byteLength))
      fail(apath, "accessor does not fit in its bufferView");
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = base + a.byteOffset + stride * i;
      for (int c = 0; c < n; ++c)
        out[i * size_t(n) + size_t(c)] =
            readComponent(p + size_t(c) * size_t(csize), a.componentType, a.normalized);
    }
  }
  if (a.sparse.isSparse) {
    const auto& sp = a.sparse;
    const int ict = sp.indices.componentType;
    const uint64_t isize = uint64_t(componentSize(ict));
    const unsigned char* ib = viewData(sp.indices.bufferView, apath + ".sparse.indices.bufferView");
    const unsigned char* vb = viewData(sp.values.bufferView, apath + ".sparse.values.bufferView");
    for (uint64_t i = 0; i < uint64_t(sp.count); ++i) {
      const double target = readComponent(ib + uint64_t(sp.indices.byteOffset) + i * isize, ict, false);
      if (target >= double(a.count)) fail(apath + ".sparse.indices", "sparse index is out of range");
      const unsigned char* p = vb + uint64_t(sp.values.byteOffset) + i * elem;
      for (int c = 0; c < n; ++c)
        out[size_t(target) * size_t(n) + size_t(c)] =
            readComponent(p + size_t(c) * size_t(csize), a.componentType, a.normalized);
    }
  }
  return out;
}

// ---------------------------------------------------------------- the model

namespace {

class Validator {
 public:
  Validator(const tinygltf::Model& m, const ValidationInput& in, std::vector<std::string>* warnings)
      : m_(m),
        opt_(*in.options),
        in_(in),
        warnings_(warnings),
        reader_(m),
        decoded_(in.predecoded_bytes) {}

  Validation run() {
    checkExtensions();
    checkBuffers();
    checkBufferViews();
    checkAccessors();
    checkMeshes();
    checkNodeGraph();
    checkNodes();
    checkScenes();
    checkMaterials();
    checkTextures();
    checkCameras();
    checkSkinsAndAnimations();
    checkIblLights();
    chooseScene();
    markUsedImages();
    checkImages();
    checkSceneEnvironment();
    checkDecodedBudget();
    return v_;
  }

 private:
  void warn(const std::string& path, const std::string& what) { warnings_->push_back(path + ": " + what); }

  void inRange(int index, size_t size, const std::string& path, const char* what, bool optional = true) {
    if (optional && index == -1) return;
    if (index < 0 || size_t(index) >= size)
      fail(path, std::string(what) + " index " + std::to_string(index) + " is out of range (the file has " +
                     str(size) + ")");
  }

  void checkExtensions() {
    for (const auto& e : m_.extensionsRequired) {
      if (e == kQuantization) quantized_ = true;
      if (!implementedExtension(e))
        fail("extensionsRequired", refusedRequired(e), LoadStatus::Unsupported);
    }
    std::set<std::string> warned;
    for (const auto& e : m_.extensionsUsed) {
      if (e == kQuantization) quantized_ = true;
      if (e == kBasisu && warned.insert(e).second)
        warn("extensionsUsed", "extension " + e +
                                   " (KTX2) is not decoded (no Debian package decodes Basis Universal); "
                                   "textures use their fallback source");
      else if (unmodelledMaterialExtension(e) && warned.insert(e).second)
        warn("extensionsUsed", "extension " + e + " is not modelled: its materials render as plain metallic-roughness");
      else if (!implementedExtension(e) && warned.insert(e).second)
        warn("extensionsUsed", "extension " + e + " is not implemented and is ignored");
    }
  }

  void checkBuffers() {
    for (size_t i = 0; i < m_.buffers.size(); ++i)
      if (m_.buffers[i].data.size() > opt_.limits.buffer_bytes)
        fail(idx("buffers", i), "the buffer is " + str(m_.buffers[i].data.size()) +
                                    " bytes, over the buffer limit of " + mb(opt_.limits.buffer_bytes) +
                                    " (raise it with --limit buffer=MB)");
  }

  void checkBufferViews() {
    for (size_t i = 0; i < m_.bufferViews.size(); ++i) {
      const auto& v = m_.bufferViews[i];
      const std::string path = idx("bufferViews", i);
      inRange(v.buffer, m_.buffers.size(), path + ".buffer", "buffer", false);
      const uint64_t size = m_.buffers[size_t(v.buffer)].data.size();
      if (v.byteOffset > size || v.byteLength > size - v.byteOffset)
        fail(path + ".byteLength", "bufferView (offset " + str(v.byteOffset) + ", length " + str(v.byteLength) +
                                       ") does not fit in buffers[" + std::to_string(v.buffer) + "] (" + str(size) +
                                       " bytes)");
      if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0))
        fail(path + ".byteStride", "byteStride " + str(v.byteStride) + " is not a multiple of 4 from 4 to 252");
    }
  }

  void checkAccessors() {
    for (size_t i = 0; i < m_.accessors.size(); ++i) {
      const auto& a = m_.accessors[i];
      const std::string path = idx("accessors", i);
      const int n = componentCount(a.type);
      const int csize = componentSize(a.componentType);
      if (n == 0) fail(path + ".type", "unknown accessor type " + std::to_string(a.type));
      if (csize == 0) fail(path + ".componentType", "unknown component type " + std::to_string(a.componentType));
      if (a.normalized && (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                           a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        fail(path + ".normalized", std::string("a ") + componentName(a.componentType) + " accessor cannot be normalized");
      if (a.count < 1) fail(path + ".count", "count must be at least 1");
      const uint64_t elem = uint64_t(n) * uint64_t(csize);
      inRange(a.bufferView, m_.bufferViews.size(), path + ".bufferView", "bufferView");
      if (a.bufferView >= 0) {
        const auto& view = m_.bufferViews[size_t(a.bufferView)];
        const uint64_t stride = view.byteStride ? uint64_t(view.byteStride) : elem;
        if (stride < elem)
          fail(idx("bufferViews", size_t(a.bufferView)) + ".byteStride",
               "byteStride " + str(stride) + " is smaller than the " + str(elem) + "-byte elements of " + path);
        // count <= byteLength first, so that the products below cannot overflow.
        const bool fits = a.count <= view.byteLength && a.byteOffset <= view.byteLength &&
                          uint64_t(a.byteOffset) + stride * uint64_t(a.count - 1) + elem <= view.byteLength;
        if (!fits)
          fail(path + ".byteOffset", "accessor (offset " + str(a.byteOffset) + ", " + str(a.count) +
                                         " elements of " + str(elem) + " bytes, stride " + str(stride) +
                                         ") does not fit in bufferViews[" + std::to_string(a.bufferView) + "] (" +
                                         str(view.byteLength) + " bytes)");
      } else if (uint64_t(a.count) > opt_.limits.decoded_bytes / elem) {
        fail(path + ".count", "an accessor of " + str(a.count) + " elements without a bufferView is over the decoded limit of " +
                                  mb(opt_.limits.decoded_bytes) + " (raise it with --limit decoded=MB)");
      }
      if (a.sparse.isSparse) checkSparse(a, path, elem);
    }
  }

  void checkSparse(const tinygltf::Accessor& a, const std::string& path, uint64_t elem) {
    const auto& sp = a.sparse;
    const std::string spath = path + ".sparse";
    if (sp.count < 1 || uint64_t(sp.count) > a.count)
      fail(spath + ".count", "sparse count " + std::to_string(sp.count) + " is not from 1 to the accessor's count " + str(a.count));
    const int ict = sp.indices.componentType;
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(spath + ".indices.componentType", "sparse indices must be unsigned byte, short or int");
    inRange(sp.indices.bufferView, m_.bufferViews.size(), spath + ".indices.bufferView", "bufferView", false);
    inRange(sp.values.bufferView, m_.bufferViews.size(), spath + ".values.bufferView", "bufferView", false);
    const uint64_t count = uint64_t(sp.count);
    const auto& iv = m_.bufferViews[size_t(sp.indices.bufferView)];
    const auto& vv = m_.bufferViews[size_t(sp.values.bufferView)];
    if (sp.indices.byteOffset < 0 || uint64_t(sp.indices.byteOffset) + count * uint64_t(componentSize(ict)) > iv.byteLength)
      fail(spath + ".indices.byteOffset", "sparse indices do not fit in bufferViews[" +
                                              std::to_string(sp.indices.bufferView) + "]");
    if (sp.values.byteOffset < 0 || uint64_t(sp.values.byteOffset) + count * elem > vv.byteLength)
      fail(spath + ".values.byteOffset", "sparse values do not fit in bufferViews[" +
                                             std::to_string(sp.values.bufferView) + "]");
  }

  // Which component types each attribute may use (glTF 2.0 3.7.2.1, and
  // KHR_mesh_quantization when the file uses it).
  std::string attributeTypeProblem(const std::string& name, const tinygltf::Accessor& a) const {
    const int ct = a.componentType;
    const bool f = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool b = ct == TINYGLTF_COMPONENT_TYPE_BYTE, ub = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    const bool s = ct == TINYGLTF_COMPONENT_TYPE_SHORT, us = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    const bool nz = a.normalized;
    auto expect = [&](int type, const char* type_name, bool ok, const char* allowed) -> std::string {
      if (a.type != type) return name + " must be " + type_name;
      if (!ok) return name + " must be " + allowed + ", not " + (nz ? "normalized " : "") + componentName(ct);
      return "";
    };
    if (name == "POSITION")
      return quantized_ ? expect(TINYGLTF_TYPE_VEC3, "VEC3", f || b || ub || s || us, "float, byte or short")
                        : expect(TINYGLTF_TYPE_VEC3, "VEC3", f, "float (or quantized with KHR_mesh_quantization)");
    if (name == "NORMAL")
      return quantized_ ? expect(TINYGLTF_TYPE_VEC3, "VEC3", f || ((b || s) && nz), "float or normalized byte or short")
                        : expect(TINYGLTF_TYPE_VEC3, "VEC3", f, "float");
    if (name == "TANGENT")
      return quantized_ ? expect(TINYGLTF_TYPE_VEC4, "VEC4", f || ((b || s) && nz), "float or normalized byte or short")
                        : expect(TINYGLTF_TYPE_VEC4, "VEC4", f, "float");
    if (name == "COLOR_0") {
      if (a.type != TINYGLTF_TYPE_VEC3 && a.type != TINYGLTF_TYPE_VEC4) return name + " must be VEC3 or VEC4";
      return expect(a.type, "", f || ((ub || us) && nz), "float or normalized unsigned byte or short");
    }
    if (name.rfind("TEXCOORD_", 0) == 0)
      return quantized_ ? expect(TINYGLTF_TYPE_VEC2, "VEC2", f || b || ub || s || us, "float, byte or short")
                        : expect(TINYGLTF_TYPE_VEC2, "VEC2", f || ((ub || us) && nz),
                                 "float or normalized unsigned byte or short");
    return "";
  }

  void checkMeshes() {
    for (size_t mi = 0; mi < m_.meshes.size(); ++mi) {
      const auto& mesh = m_.meshes[mi];
      for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const auto& p = mesh.primitives[pi];
        const std::string path = idx("meshes", mi) + ".primitives[" + str(pi) + "]";
        checkPrimitive(p, path);
      }
    }
  }

  void checkPrimitive(const tinygltf::Primitive& p, const std::string& path) {
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(path + ".mode", "unknown primitive mode " + std::to_string(p.mode));
    inRange(p.material, m_.materials.size(), path + ".material", "material");
    std::string first;
    uint64_t count = 0;
    auto pos = p.attributes.find("POSITION");
    if (pos != p.attributes.end()) {
      inRange(pos->second, m_.accessors.size(), path + ".attributes.POSITION", "accessor", false);
      first = "POSITION";
      count = m_.accessors[size_t(pos->second)].count;
    }
    for (const auto& [name, index] : p.attributes) {
      const std::string apath = path + ".attributes." + name;
      inRange(index, m_.accessors.size(), apath, "accessor", false);
      const auto& a = m_.accessors[size_t(index)];
      const std::string problem = attributeTypeProblem(name, a);
      if (!problem.empty()) fail(idx("accessors", size_t(index)), problem + " (used as " + apath + ")");
      if (first.empty()) {
        first = name;
        count = a.count;
      } else if (a.count != count) {
        fail(apath, name + " has " + str(a.count) + " elements, " + first + " has " + str(count));
      }
    }
    for (size_t t = 0; t < p.targets.size(); ++t)
      for (const auto& [name, index] : p.targets[t])
        inRange(index, m_.accessors.size(), path + ".targets[" + str(t) + "]." + name, "accessor", false);
    if (p.indices >= 0) {
      inRange(p.indices, m_.accessors.size(), path + ".indices", "accessor");
      const auto& a = m_.accessors[size_t(p.indices)];
      const std::string ipath = idx("accessors", size_t(p.indices));
      const int ct = a.componentType;
      if (a.type != TINYGLTF_TYPE_SCALAR) fail(ipath + ".type", "indices must be SCALAR (used as " + path + ".indices)");
      if ((ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
           ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
          a.normalized)
        fail(ipath + ".componentType", std::string("indices must be unsigned byte, short or int, not ") +
                                           (a.normalized ? "normalized " : "") + componentName(ct) + " (used as " +
                                           path + ".indices)");
    } else if (p.indices != -1) {
      inRange(p.indices, m_.accessors.size(), path + ".indices", "accessor");
    }
    if (pos == p.attributes.end()) return;
    // Values: read once here; the builder reads them again after validation.
    if (p.indices >= 0 && checked_indices_.insert({p.indices, count}).second) {
      checkReadable(p.indices);
      const auto values = reader_.read(p.indices);
      for (size_t i = 0; i < values.size(); ++i)
        if (values[i] >= double(count))
          fail(idx("accessors", size_t(p.indices)),
               "index " + str(uint64_t(values[i])) + " at position " + str(i) + " is not below the vertex count " +
                   str(count) + " of " + path);
    }
    for (const char* name : {"POSITION", "NORMAL", "TEXCOORD_0", "TEXCOORD_1", "TANGENT", "COLOR_0"}) {
      auto it = p.attributes.find(name);
      if (it == p.attributes.end() || !checked_values_.insert(it->second).second) continue;
      checkReadable(it->second);
      const auto values = reader_.read(it->second);
      const size_t n = size_t(componentCount(m_.accessors[size_t(it->second)].type));
      for (size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]))
          fail(idx("accessors", size_t(it->second)), std::string(name) + " has a non-finite value at element " +
                                                         str(i / n) + " (used as " + path + ".attributes." + name + ")");
      if (std::strcmp(name, "NORMAL") == 0) {
        size_t zero = 0;
        for (size_t i = 0; i + 2 < values.size(); i += 3)
          if (values[i] * values[i] + values[i + 1] * values[i + 1] + values[i + 2] * values[i + 2] < 1e-40) ++zero;
        if (zero) warn(path + ".attributes.NORMAL", str(zero) + " zero-length normals");
      }
    }
  }

  // An accessor is read as doubles (8 bytes a component, whatever its type): bound that
  // allocation by the decoded limit before it is made.
  void checkReadable(int index) {
    const auto& a = m_.accessors[size_t(index)];
    const uint64_t doubles = uint64_t(a.count) * uint64_t(componentCount(a.type));
    if (doubles > opt_.limits.decoded_bytes / 8)
      fail(idx("accessors", size_t(index)), "reading the accessor's " + str(a.count) +
                                                " elements needs more than the decoded limit of " +
                                                mb(opt_.limits.decoded_bytes) + " (raise it with --limit decoded=MB)");
  }

  // Over all nodes, reached or not: one parent at most, no cycle, bounded depth.
  void checkNodeGraph() {
    const size_t n = m_.nodes.size();
    parent_.assign(n, -1);
    for (size_t i = 0; i < n; ++i) {
      const auto& node = m_.nodes[i];
      for (size_t c = 0; c < node.children.size(); ++c) {
        const int child = node.children[c];
        const std::string cpath = idx("nodes", i) + ".children[" + str(c) + "]";
        inRange(child, n, cpath, "node", false);
        if (size_t(child) == i) fail(cpath, "node is its own child");
        if (parent_[size_t(child)] >= 0)
          fail(cpath, "nodes[" + std::to_string(child) + "] already has the parent nodes[" +
                          std::to_string(parent_[size_t(child)]) + "]; the node graph must be a tree");
        parent_[size_t(child)] = int(i);
      }
    }
    // With one parent each, a cycle is a parent chain that comes back to itself.
    std::vector<int> state(n, 0);  // 0 unseen, 1 on the current chain, 2 done
    std::vector<int> depth(n, 0);
    for (size_t start = 0; start < n; ++start) {
      std::vector<int> chain;
      int cur = int(start);
      while (cur >= 0 && state[size_t(cur)] == 0) {
        state[size_t(cur)] = 1;
        chain.push_back(cur);
        cur = parent_[size_t(cur)];
      }
      if (cur >= 0 && state[size_t(cur)] == 1)
        fail(idx("nodes", size_t(cur)), "node is its own ancestor (a cycle in the node graph)");
      int d = cur >= 0 ? depth[size_t(cur)] : -1;
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        depth[size_t(*it)] = ++d;
        state[size_t(*it)] = 2;
        if (d > kMaxNodeDepth)
          fail(idx("nodes", size_t(*it)), "node hierarchy is deeper than " + std::to_string(kMaxNodeDepth) + " levels");
      }
    }
  }

  void checkNodes() {
    for (size_t i = 0; i < m_.nodes.size(); ++i) {
      const auto& node = m_.nodes[i];
      const std::string path = idx("nodes", i);
      inRange(node.mesh, m_.meshes.size(), path + ".mesh", "mesh");
      inRange(node.camera, m_.cameras.size(), path + ".camera", "camera");
      inRange(node.skin, m_.skins.size(), path + ".skin", "skin");
      if (!node.matrix.empty()) {
        if (node.matrix.size() != 16) fail(path + ".matrix", "matrix must have 16 numbers, not " + str(node.matrix.size()));
        for (double x : node.matrix)
          if (!std::isfinite(x)) fail(path + ".matrix", "matrix is not finite");
      }
      auto check = [&](const std::vector<double>& v, size_t size, const char* name) {
        if (v.empty()) return;
        if (v.size() != size)
          fail(path + "." + name, std::string(name) + " must have " + str(size) + " numbers, not " + str(v.size()));
        for (double x : v)
          if (!std::isfinite(x)) fail(path + "." + name, std::string(name) + " is not finite");
      };
      check(node.translation, 3, "translation");
      check(node.rotation, 4, "rotation");
      check(node.scale, 3, "scale");
      if (node.rotation.size() == 4) {
        const auto& q = node.rotation;
        if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] == 0.0)
          warn(path + ".rotation", "rotation is a zero quaternion; the identity is used");
      }
    }
  }

  void checkScenes() {
    for (size_t s = 0; s < m_.scenes.size(); ++s) {
      std::set<int> seen;
      const auto& roots = m_.scenes[s].nodes;
      for (size_t k = 0; k < roots.size(); ++k) {
        const std::string path = idx("scenes", s) + ".nodes[" + str(k) + "]";
        inRange(roots[k], m_.nodes.size(), path, "node", false);
        if (parent_[size_t(roots[k])] >= 0)
          fail(path, "nodes[" + std::to_string(roots[k]) + "] is a child of nodes[" +
                         std::to_string(parent_[size_t(roots[k])]) + "] and cannot be a scene root");
        if (!seen.insert(roots[k]).second) fail(path, "nodes[" + std::to_string(roots[k]) + "] is listed twice");
      }
    }
    if (m_.defaultScene != -1) inRange(m_.defaultScene, m_.scenes.size(), "scene", "scene", false);
  }

  void checkTextureInfo(int index, int texcoord, const std::string& path) {
    inRange(index, m_.textures.size(), path + ".index", "texture");
    if (index >= 0 && texcoord < 0) fail(path + ".texCoord", "texCoord must be >= 0");
  }

  // KHR_texture_transform of a texture reference: finite offset[2], rotation, scale[2] and
  // a texCoord >= 0, each optional.
  void checkTextureTransform(const tinygltf::ExtensionMap& extensions, const std::string& path) {
    auto it = extensions.find(kTextureTransform);
    if (it == extensions.end()) return;
    const std::string xpath = path + ".extensions." + kTextureTransform;
    const tinygltf::Value& x = it->second;
    if (!x.IsObject()) fail(xpath, "must be an object");
    for (const char* key : {"offset", "scale"})
      if (const auto* v = member(x, key)) {
        bool ok = v->IsArray() && v->ArrayLen() == 2;
        for (int k = 0; ok && k < 2; ++k) ok = finiteNumber(v->Get(k));
        if (!ok) fail(xpath + "." + key, std::string(key) + " must be 2 finite numbers");
      }
    if (const auto* r = member(x, "rotation"))
      if (!finiteNumber(*r)) fail(xpath + ".rotation", "rotation must be a finite number");
    if (const auto* tc = member(x, "texCoord"))
      if (!tc->IsInt() || tc->GetNumberAsInt() < 0) fail(xpath + ".texCoord", "texCoord must be an integer >= 0");
  }

  // The texture coordinate set a texture reference reads: KHR_texture_transform's texCoord
  // overrides the reference's own.
  static int effectiveTexcoord(int texcoord, const tinygltf::ExtensionMap& extensions) {
    auto it = extensions.find(kTextureTransform);
    if (it == extensions.end()) return texcoord;
    const auto* tc = member(it->second, "texCoord");
    return tc && tc->IsInt() ? tc->GetNumberAsInt() : texcoord;
  }

  void checkMaterials() {
    for (size_t i = 0; i < m_.materials.size(); ++i) {
      const auto& mat = m_.materials[i];
      const std::string path = idx("materials", i);
      const auto& pbr = mat.pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() != 4 ||
          !std::all_of(pbr.baseColorFactor.begin(), pbr.baseColorFactor.end(), [](double x) { return std::isfinite(x); }))
        fail(path + ".pbrMetallicRoughness.baseColorFactor", "baseColorFactor must be 4 finite numbers");
      if (!std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor))
        fail(path + ".pbrMetallicRoughness", "metallicFactor and roughnessFactor must be finite");
      if (!std::isfinite(mat.normalTexture.scale)) fail(path + ".normalTexture.scale", "scale must be finite");
      checkTextureInfo(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, path + ".pbrMetallicRoughness.baseColorTexture");
      checkTextureTransform(pbr.baseColorTexture.extensions, path + ".pbrMetallicRoughness.baseColorTexture");
      checkTextureTransform(mat.normalTexture.extensions, path + ".normalTexture");
      if (mat.alphaMode != "OPAQUE" && mat.alphaMode != "MASK" && mat.alphaMode != "BLEND")
        fail(path + ".alphaMode", "alphaMode must be OPAQUE, MASK or BLEND, not '" + mat.alphaMode + "'");
      if (!std::isfinite(mat.alphaCutoff) || mat.alphaCutoff < 0.0)
        fail(path + ".alphaCutoff", "alphaCutoff must be a finite number >= 0");
      checkTextureInfo(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                       path + ".pbrMetallicRoughness.metallicRoughnessTexture");
      checkTextureInfo(mat.normalTexture.index, mat.normalTexture.texCoord, path + ".normalTexture");
      checkTextureInfo(mat.occlusionTexture.index, mat.occlusionTexture.texCoord, path + ".occlusionTexture");
      checkTextureInfo(mat.emissiveTexture.index, mat.emissiveTexture.texCoord, path + ".emissiveTexture");
      checkTextureTransform(pbr.metallicRoughnessTexture.extensions, path + ".pbrMetallicRoughness.metallicRoughnessTexture");
      checkTextureTransform(mat.occlusionTexture.extensions, path + ".occlusionTexture");
      checkTextureTransform(mat.emissiveTexture.extensions, path + ".emissiveTexture");
      if (mat.emissiveFactor.size() != 3 ||
          !std::all_of(mat.emissiveFactor.begin(), mat.emissiveFactor.end(), [](double x) { return std::isfinite(x) && x >= 0.0; }))
        fail(path + ".emissiveFactor", "emissiveFactor must be 3 finite numbers >= 0");
      if (!std::isfinite(mat.occlusionTexture.strength))
        fail(path + ".occlusionTexture.strength", "strength must be finite");
      if (auto es = mat.extensions.find(kEmissiveStrength); es != mat.extensions.end()) {
        const auto* v = member(es->second, "emissiveStrength");
        if (v && (!finiteNumber(*v) || !(v->GetNumberAsDouble() >= 0.0)))
          fail(path + ".extensions." + kEmissiveStrength + ".emissiveStrength", "emissiveStrength must be a finite number >= 0");
      }
    }
  }

  void checkTextures() {
    for (size_t i = 0; i < m_.textures.size(); ++i) {
      const auto& t = m_.textures[i];
      const std::string path = idx("textures", i);
      inRange(t.sampler, m_.samplers.size(), path + ".sampler", "sampler");
      inRange(t.source, m_.images.size(), path + ".source", "image");
      if (t.source == -1) warn(path, "texture has no source image (an extension may supply one); it is not drawn");
    }
  }

  void checkCameras() {
    for (size_t i = 0; i < m_.cameras.size(); ++i) {
      const auto& gc = m_.cameras[i];
      const std::string path = idx("cameras", i);
      if (gc.type == "perspective") {
        const auto& p = gc.perspective;
        if (!(p.yfov > 0.0 && p.yfov < M_PI)) fail(path + ".perspective.yfov", "yfov must be in (0, pi)");
        if (!(p.znear > 0.0) || !std::isfinite(p.znear)) fail(path + ".perspective.znear", "znear must be positive");
        if (p.zfar != 0.0 && !(p.zfar > p.znear && std::isfinite(p.zfar)))
          fail(path + ".perspective.zfar", "zfar must be greater than znear");
        if (!std::isfinite(p.aspectRatio) || p.aspectRatio < 0.0)
          fail(path + ".perspective.aspectRatio", "aspectRatio must be a positive number");
      } else if (gc.type == "orthographic") {
        const auto& o = gc.orthographic;
        if (!(o.xmag != 0.0 && o.ymag != 0.0) || !std::isfinite(o.xmag) || !std::isfinite(o.ymag))
          fail(path + ".orthographic", "xmag and ymag must be non-zero");
        if (!(o.zfar > o.znear && o.znear >= 0.0) || !std::isfinite(o.zfar))
          fail(path + ".orthographic.zfar", "zfar must be greater than znear >= 0");
      } else {
        fail(path + ".type", "unknown camera type '" + gc.type + "'");
      }
    }
  }

  void checkSkinsAndAnimations() {
    for (size_t i = 0; i < m_.skins.size(); ++i) {
      const auto& s = m_.skins[i];
      const std::string path = idx("skins", i);
      inRange(s.inverseBindMatrices, m_.accessors.size(), path + ".inverseBindMatrices", "accessor");
      inRange(s.skeleton, m_.nodes.size(), path + ".skeleton", "node");
      for (size_t j = 0; j < s.joints.size(); ++j)
        inRange(s.joints[j], m_.nodes.size(), path + ".joints[" + str(j) + "]", "node", false);
    }
    for (size_t i = 0; i < m_.animations.size(); ++i) {
      const auto& an = m_.animations[i];
      const std::string path = idx("animations", i);
      for (size_t c = 0; c < an.channels.size(); ++c) {
        const std::string cpath = path + ".channels[" + str(c) + "]";
        inRange(an.channels[c].sampler, an.samplers.size(), cpath + ".sampler", "sampler", false);
        inRange(an.channels[c].target_node, m_.nodes.size(), cpath + ".target.node", "node");
      }
      for (size_t s = 0; s < an.samplers.size(); ++s) {
        const std::string spath = path + ".samplers[" + str(s) + "]";
        inRange(an.samplers[s].input, m_.accessors.size(), spath + ".input", "accessor", false);
        inRange(an.samplers[s].output, m_.accessors.size(), spath + ".output", "accessor", false);
      }
    }
  }

  // Every light of the root extension, used or not (conventions.md).
  void checkIblLights() {
    auto root = m_.extensions.find(kIbl);
    if (root == m_.extensions.end()) return;
    const std::string rpath = std::string("extensions.") + kIbl;
    const auto* lights = member(root->second, "lights");
    if (!lights || !lights->IsArray()) fail(rpath + ".lights", "the lights array is missing");
    for (size_t li = 0; li < lights->ArrayLen(); ++li) {
      const tinygltf::Value& l = lights->Get(int(li));
      const std::string lpath = rpath + ".lights[" + str(li) + "]";
      if (!l.IsObject()) fail(lpath, "a light must be an object");
      CheckedLight checked;
      checked.path = lpath;
      if (const auto* r = member(l, "rotation")) {
        if (!r->IsArray() || r->ArrayLen() != 4) fail(lpath + ".rotation", "rotation must have 4 numbers");
        double len2 = 0.0;
        for (int k = 0; k < 4; ++k) {
          if (!r->Get(k).IsNumber()) fail(lpath + ".rotation", "rotation must have 4 numbers");
          const double q = r->Get(k).GetNumberAsDouble();
          len2 += q * q;
        }
        const double len = std::sqrt(len2);
        if (!std::isfinite(len) || len == 0.0) fail(lpath + ".rotation", "rotation is zero or not finite");
        if (std::abs(len - 1.0) > 1e-6) warn(lpath + ".rotation", "rotation is not of unit length; normalised");
        // glTF writes (x, y, z, w).
        checked.rotation = glm::dquat(r->Get(3).GetNumberAsDouble() / len, r->Get(0).GetNumberAsDouble() / len,
                                      r->Get(1).GetNumberAsDouble() / len, r->Get(2).GetNumberAsDouble() / len);
      }
      if (const auto* in = member(l, "intensity")) {
        if (!finiteNumber(*in) || !(in->GetNumberAsDouble() >= 0.0))
          fail(lpath + ".intensity", "intensity must be a finite number >= 0");
        checked.intensity = float(in->GetNumberAsDouble());
      }
      if (const auto* sh = member(l, "irradianceCoefficients")) {
        bool ok = sh->IsArray() && sh->ArrayLen() == 9;
        std::array<glm::dvec3, 9> c{};
        for (size_t k = 0; ok && k < 9; ++k) {
          const auto& row = sh->Get(int(k));
          ok = row.IsArray() && row.ArrayLen() == 3;
          for (int ch = 0; ok && ch < 3; ++ch) {
            ok = finiteNumber(row.Get(ch));
            if (ok) c[k][ch] = row.Get(ch).GetNumberAsDouble();
          }
        }
        if (!ok) fail(lpath + ".irradianceCoefficients", "must be 9 rows of 3 finite numbers");
        checked.irradiance = c;
      }
      const auto* size_v = member(l, "specularImageSize");
      if (!size_v || !size_v->IsInt()) fail(lpath + ".specularImageSize", "specularImageSize must be an integer");
      const int size = size_v->GetNumberAsInt();
      if (size <= 0 || (size & (size - 1)) != 0)
        fail(lpath + ".specularImageSize", "specularImageSize must be a power of two");
      const auto* mips = member(l, "specularImages");
      if (!mips || !mips->IsArray() || mips->ArrayLen() == 0)
        fail(lpath + ".specularImages", "specularImages must hold at least one mip level");
      checked.size = size;
      for (size_t mip = 0; mip < mips->ArrayLen(); ++mip) {
        const auto& row = mips->Get(int(mip));
        const std::string mpath = lpath + ".specularImages[" + str(mip) + "]";
        if (!row.IsArray() || row.ArrayLen() != 6) fail(mpath, "each mip level needs 6 image indices");
        std::array<int, 6> faces{};
        for (int f = 0; f < 6; ++f) {
          const auto& iv = row.Get(f);
          if (!iv.IsInt() || iv.GetNumberAsInt() < 0 || size_t(iv.GetNumberAsInt()) >= m_.images.size())
            fail(mpath + "[" + std::to_string(f) + "]", "image index is out of range");
          faces[size_t(f)] = iv.GetNumberAsInt();
        }
        checked.faces.push_back(faces);
      }
      lights_.push_back(std::move(checked));
    }
    have_lights_ = true;
  }

  void chooseScene() {
    const int chosen = opt_.scene >= 0 ? opt_.scene : (m_.defaultScene >= 0 ? m_.defaultScene : 0);
    if (m_.scenes.empty()) {
      if (opt_.scene > 0)
        fail("scenes", "the file has no scenes; --scene " + std::to_string(opt_.scene) + " does not exist");
      for (size_t i = 0; i < m_.nodes.size(); ++i)
        if (parent_[i] < 0) v_.roots.push_back(int(i));
      warn("scenes", "the file has no scenes; its root nodes are rendered");
      return;
    }
    if (size_t(chosen) >= m_.scenes.size())
      fail(opt_.scene >= 0 ? "scenes" : "scene", "scene " + std::to_string(chosen) + " does not exist (the file has " +
                                                     str(m_.scenes.size()) + ")");
    v_.scene_index = chosen;
    v_.roots = m_.scenes[size_t(chosen)].nodes;
    const auto& sc = m_.scenes[size_t(chosen)];
    auto it = sc.extensions.find(kIbl);
    if (it == sc.extensions.end()) return;
    const std::string spath = idx("scenes", size_t(chosen)) + ".extensions." + kIbl;
    const auto* light_v = member(it->second, "light");
    if (!light_v || !light_v->IsInt()) fail(spath + ".light", "light must be an integer");
    if (!have_lights_) fail(std::string("extensions.") + kIbl + ".lights", "the lights array is missing");
    const int light = light_v->GetNumberAsInt();
    if (light < 0 || size_t(light) >= lights_.size())
      fail(spath + ".light", "light index " + std::to_string(light) + " is out of range");
    v_.ibl_light = light;
    v_.light = lights_[size_t(light)];
  }

  // The images the builder decodes: textures of materials of drawn primitives in
  // the chosen scene, as its options ask (base colour from Part 3, normal maps
  // from Part 4 where their TEXCOORD set exists), TEXCOORD_0 and TEXCOORD_1 only.
  void markUsedImages() {
    v_.image_used.assign(m_.images.size(), false);
    std::vector<int> stack(v_.roots.begin(), v_.roots.end());
    while (!stack.empty()) {
      const auto& node = m_.nodes[size_t(stack.back())];
      stack.pop_back();
      for (int c : node.children) stack.push_back(c);
      if (node.mesh < 0) continue;
      for (const auto& p : m_.meshes[size_t(node.mesh)].primitives) {
        const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
        if (mode < TINYGLTF_MODE_TRIANGLES || !p.attributes.count("POSITION")) continue;
        reached_primitives_.push_back({&p, idx("meshes", size_t(node.mesh)) + ".primitives[" +
                                               str(size_t(&p - m_.meshes[size_t(node.mesh)].primitives.data())) + "]"});
        if (p.material < 0) {
          v_.any_pbr = v_.any_pbr || pbrShaded(nullptr, opt_.shading, opt_.part);
          continue;
        }
        const auto& mat = m_.materials[size_t(p.material)];
        v_.any_pbr = v_.any_pbr || pbrMaterial(mat);
        // TEXCOORD_0 and TEXCOORD_1 are read; a normal map needs its set present.
        auto use = [&](int texture, int texcoord, const tinygltf::ExtensionMap& ext, bool needs_set) {
          texcoord = effectiveTexcoord(texcoord, ext);
          if (texture < 0 || texcoord < 0 || texcoord > 1) return;
          if (needs_set && !p.attributes.count("TEXCOORD_" + std::to_string(texcoord))) return;
          const int source = m_.textures[size_t(texture)].source;
          if (source >= 0) v_.image_used[size_t(source)] = true;
        };
        const auto& bct = mat.pbrMetallicRoughness.baseColorTexture;
        if (opt_.decode_base_color) use(bct.index, bct.texCoord, bct.extensions, false);
        if (opt_.decode_normal_maps)
          use(mat.normalTexture.index, mat.normalTexture.texCoord, mat.normalTexture.extensions, true);
        // The pbr model's maps, only for a material it shades, and only where they can
        // change a pixel (an occlusion of strength 0 or an emissive map times black does not).
        if (opt_.decode_pbr_maps && pbrMaterial(mat) && !mat.extensions.count(kUnlit)) {
          const auto& mr = mat.pbrMetallicRoughness.metallicRoughnessTexture;
          use(mr.index, mr.texCoord, mr.extensions, true);
          if (mat.occlusionTexture.strength != 0.0)
            use(mat.occlusionTexture.index, mat.occlusionTexture.texCoord, mat.occlusionTexture.extensions, true);
          if (emissiveStrength(mat) > 0.0 && mat.emissiveFactor.size() == 3 &&
              (mat.emissiveFactor[0] > 0.0 || mat.emissiveFactor[1] > 0.0 || mat.emissiveFactor[2] > 0.0))
            use(mat.emissiveTexture.index, mat.emissiveTexture.texCoord, mat.emissiveTexture.extensions, true);
        }
      }
    }
  }

  // KHR_materials_emissive_strength's factor, 1 without it.
  static double emissiveStrength(const tinygltf::Material& mat) {
    auto es = mat.extensions.find(kEmissiveStrength);
    if (es == mat.extensions.end()) return 1.0;
    const auto* v = member(es->second, "emissiveStrength");
    return v ? v->GetNumberAsDouble() : 1.0;
  }

  // Whether --shading's rule gives `mat` the pbr model (scene.h pbrShaded), on the glTF
  // material before it is built; the builder's Material answers the same.
  bool pbrMaterial(const tinygltf::Material& mat) const {
    if (opt_.part < 3 || opt_.shading == Shading::Worksheet) return false;
    if (opt_.shading == Shading::Pbr) return true;
    const auto& pbr = mat.pbrMetallicRoughness;
    const auto& mr = pbr.metallicRoughnessTexture;
    const int mr_set = effectiveTexcoord(mr.texCoord, mr.extensions);
    const bool mr_map = mr.index >= 0 && m_.textures[size_t(mr.index)].source >= 0 && mr_set >= 0 && mr_set <= 1;
    TangentFrameRequest frame = TangentFrameRequest::Auto;
    if (const auto* tf = member(mat.extras, "tangentFrame"); tf && tf->IsString() && tf->Get<std::string>() == "worksheet")
      frame = TangentFrameRequest::Worksheet;
    return !worksheetMaterial(float(pbr.metallicFactor), float(pbr.roughnessFactor), mr_map, frame);
  }

  // "" when image `i` has bytes that probe well; else why not.
  std::string imageProblem(size_t i, ImageProbe* probe, std::string* field) {
    const auto& img = m_.images[i];
    if (i < in_.image_problems->size() && !(*in_.image_problems)[i].empty()) return (*in_.image_problems)[i];
    if (img.image.empty()) {
      if (img.uri.empty()) return "image has no data";
      auto it = in_.uri_refusals->find(tinygltfUriDecode(img.uri));
      *field = ".uri";
      return "cannot read image file '" + img.uri + "'" +
             (it != in_.uri_refusals->end() ? ": it " + it->second : std::string());
    }
    std::string err;
    if (!probeImage(img.image, "", probe, &err)) return err;
    if (uint64_t(probe->width) * uint64_t(probe->height) > opt_.limits.pixels)
      return "image is " + std::to_string(probe->width) + "x" + std::to_string(probe->height) +
             " pixels, over the pixels limit of " + str(opt_.limits.pixels) + " (raise it with --limit pixels=N)";
    return "";
  }

  void checkImages() {
    probes_.assign(m_.images.size(), ImageProbe());
    v_.image_sizes.assign(m_.images.size(), {0, 0});
    v_.image_headers.assign(m_.images.size(), {});
    for (size_t i = 0; i < m_.images.size(); ++i) {
      std::string field;
      const std::string problem = imageProblem(i, &probes_[i], &field);
      if (problem.empty()) v_.image_sizes[i] = {probes_[i].width, probes_[i].height};
      if (problem.empty()) v_.image_headers[i] = {probes_[i].channels, probes_[i].is_float, probes_[i].idct_scaled};
      if (problem.empty()) {
        if (v_.image_used[i]) addDecoded(imageBytes(probes_[i]), idx("images", i));
        const auto& bytes = m_.images[i].image;
        if (in_.streams && bytes.size() >= 12 && std::memcmp(bytes.data() + 8, "WEBP", 4) == 0)
          in_.streams->push_back({kWebp, idx("images", i), bytes.size(), imageBytes(probes_[i])});
        continue;
      }
      // A KTX2 image (KHR_texture_basisu) is never decoded: the extension's one warning covers it.
      if (!v_.image_used[i] && isKtx2(m_.images[i])) continue;
      if (v_.image_used[i] || iblFace(i)) fail(idx("images", i) + field, problem);
      warn(idx("images", i) + field, problem + " (the image is not used)");
    }
  }

  static bool isKtx2(const tinygltf::Image& img) {
    static const unsigned char kMagic[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    return img.mimeType == "image/ktx2" ||
           (img.image.size() >= 12 && std::memcmp(img.image.data(), kMagic, 12) == 0);
  }

  // Whether image i is a mip-0 face of the scene's light (the one environment decode).
  bool iblFace(size_t i) const {
    if (v_.ibl_light < 0 || !opt_.env.empty()) return false;
    for (int image : v_.light.faces[0])
      if (size_t(image) == i) return true;
    return false;
  }

  static uint64_t imageBytes(const ImageProbe& p) {
    return uint64_t(p.width) * uint64_t(p.height) * uint64_t(p.channels) * (p.is_float ? 4 : 1);
  }

  void checkSceneEnvironment() {
    if (v_.ibl_light < 0 || !opt_.env.empty()) return;
    const std::string& lpath = v_.light.path;
    const int size = v_.light.size;
    for (int f = 0; f < 6; ++f) {
      const size_t image = size_t(v_.light.faces[0][size_t(f)]);
      const auto& p = probes_[image];
      if (p.width != size || p.height != size)
        fail(idx("images", image), "face is " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                                       ", specularImageSize says " + std::to_string(size) + " (used as " + lpath +
                                       ".specularImages[0][" + std::to_string(f) + "])");
      // RGBD faces become 3 floats per texel.
      addDecoded(uint64_t(size) * uint64_t(size) * 16, idx("images", image));
    }
  }

  void checkDecodedBudget() {
    for (const auto& [p, path] : reached_primitives_) {
      const uint64_t vertices = m_.accessors[size_t(p->attributes.at("POSITION"))].count;
      const uint64_t indices = p->indices >= 0 ? m_.accessors[size_t(p->indices)].count : vertices;
      // Positions, normals, texcoords and tangents as float; a strip or fan as a list;
      // without NORMAL the vertices are unwelded per triangle corner.
      uint64_t bytes = vertices * 48 + indices * 12;
      if (!p->attributes.count("NORMAL")) bytes += indices * 3 * 48;
      addDecoded(bytes, path);
    }
  }

  void addDecoded(uint64_t bytes, const std::string& path) {
    decoded_ += bytes;
    if (decoded_ > opt_.limits.decoded_bytes)
      fail(path, "decoding the scene needs more than the decoded limit of " + mb(opt_.limits.decoded_bytes) +
                     " (raise it with --limit decoded=MB)");
  }

  const tinygltf::Model& m_;
  const LoadOptions& opt_;
  const ValidationInput& in_;
  std::vector<std::string>* warnings_;
  AccessorReader reader_;
  Validation v_;
  bool quantized_ = false;
  std::vector<int> parent_;
  std::set<std::pair<int, uint64_t>> checked_indices_;
  std::set<int> checked_values_;
  std::vector<CheckedLight> lights_;  // every light of the file, checked
  bool have_lights_ = false;  // the file has the lights array
  std::vector<ImageProbe> probes_;
  std::vector<std::pair<const tinygltf::Primitive*, std::string>> reached_primitives_;
  uint64_t decoded_ = 0;
};

}  // namespace

Validation validateModel(const tinygltf::Model& m, const ValidationInput& in, std::vector<std::string>* warnings) {
  return Validator(m, in, warnings).run();
}

}  // namespace gp::detail
