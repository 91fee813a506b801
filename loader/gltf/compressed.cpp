#include "gltf/compressed.h"

#include <meshoptimizer.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "codec_modules.h"
#include "gltf/validate.h"
#include "module_open.h"

namespace gp::detail {
namespace {

std::string str(uint64_t v) { return std::to_string(v); }
std::string mb(uint64_t bytes) {
  return bytes % (uint64_t(1) << 20) == 0 ? std::to_string(bytes >> 20) + " MB" : std::to_string(bytes) + " bytes";
}
uint32_t le32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
void put32(unsigned char* p, uint32_t v) {
  for (int k = 0; k < 4; ++k) p[k] = static_cast<unsigned char>(v >> (8 * k));
}

// 4 zero bytes: tinygltf refuses an empty data: URI.
constexpr const char* kEmptyUri = "data:application/octet-stream;base64,AAAAAA==";

bool contains(const unsigned char* data, size_t size, const char* needle) {
  const size_t n = std::strlen(needle);
  for (size_t i = 0; i + n <= size; ++i)
    if (data[i] == static_cast<unsigned char>(needle[0]) && std::memcmp(data + i, needle, n) == 0) return true;
  return false;
}

}  // namespace

bool prepareCompressedJson(const std::vector<unsigned char>& bytes, std::vector<unsigned char>* out,
                           FallbackBuffers* fallbacks) {
  // The prescan has checked the GLB container and the JSON's depth.
  const bool glb = bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const unsigned char* json = glb ? bytes.data() + 20 : bytes.data();
  const size_t json_size = glb ? size_t(le32(&bytes[12])) : bytes.size();
  if (!contains(json, json_size, "fallback") && !contains(json, json_size, kDraco)) return false;
  auto doc = nlohmann::json::parse(json, json + json_size, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return false;  // tinygltf reports it
  bool changed = false;
  auto buffers = doc.find("buffers");
  for (size_t i = 0; buffers != doc.end() && buffers->is_array() && i < buffers->size(); ++i) {
    auto& b = (*buffers)[i];
    if (!b.is_object()) continue;
    const auto ext = b.find("extensions");
    if (ext == b.end() || !ext->is_object()) continue;
    const auto mo = ext->find(kMeshopt);
    if (mo == ext->end() || !mo->is_object()) continue;
    const auto fb = mo->find("fallback");
    if (fb == mo->end() || !fb->is_boolean() || !fb->get<bool>()) continue;
    const auto len = b.find("byteLength");
    if (len == b.end() || !len->is_number_unsigned())
      fail(idx("buffers", i) + ".byteLength", "a fallback buffer needs an integer byteLength >= 0");
    (*fallbacks)[i] = len->get<uint64_t>();
    b["uri"] = kEmptyUri;
    b["byteLength"] = 4;
    changed = true;
  }
  // tinygltf refuses an indices accessor without a bufferView, which a Draco primitive's
  // indices have: they get the Draco bufferView until decodeCompressed gives them theirs.
  auto meshes = doc.find("meshes");
  auto accessors = doc.find("accessors");
  auto views = doc.find("bufferViews");
  const size_t view_count = views != doc.end() && views->is_array() ? views->size() : 0;
  if (meshes != doc.end() && meshes->is_array() && accessors != doc.end() && accessors->is_array())
    for (size_t mi = 0; mi < meshes->size(); ++mi) {
      auto& mesh = (*meshes)[mi];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
        auto& p = mesh["primitives"][pi];
        if (!p.is_object() || !p.contains("extensions") || !p["extensions"].is_object()) continue;
        const auto& ext = p["extensions"];
        if (!ext.contains(kDraco) || !ext[kDraco].is_object()) continue;
        const auto& d = ext[kDraco];
        if (!d.contains("bufferView") || !d["bufferView"].is_number_unsigned()) continue;
        // Here, before tinygltf, which would name the indices accessor instead.
        if (d["bufferView"].get<uint64_t>() >= view_count)
          fail(idx("meshes", mi) + ".primitives[" + std::to_string(pi) + "].extensions." + kDraco + ".bufferView",
               "bufferView index " + std::to_string(d["bufferView"].get<uint64_t>()) + " is out of range (the file has " +
                   std::to_string(view_count) + ")");
        if (!p.contains("indices") || !p["indices"].is_number_unsigned()) continue;
        const uint64_t a = p["indices"].get<uint64_t>();
        if (a >= accessors->size() || !(*accessors)[a].is_object() || (*accessors)[a].contains("bufferView")) continue;
        (*accessors)[a]["bufferView"] = d["bufferView"];
        changed = true;
      }
    }
  if (!changed) return false;
  std::string text = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (!glb) {
    out->assign(text.begin(), text.end());
    return true;
  }
  while (text.size() % 4) text.push_back(' ');
  const size_t rest = 20 + json_size;  // the chunks after JSON, as they are
  const uint64_t total = 20 + uint64_t(text.size()) + (bytes.size() - rest);
  if (total > std::numeric_limits<uint32_t>::max()) fail("GLB header", "the file is over 4 GB");
  out->resize(size_t(total));
  std::memcpy(out->data(), bytes.data(), 12);
  put32(out->data() + 8, uint32_t(total));
  put32(out->data() + 12, uint32_t(text.size()));
  std::memcpy(out->data() + 16, bytes.data() + 16, 4);
  std::memcpy(out->data() + 20, text.data(), text.size());
  std::memcpy(out->data() + 20 + text.size(), bytes.data() + rest, bytes.size() - rest);
  return true;
}

namespace {

const tinygltf::Value* member(const tinygltf::Value& v, const char* key) {
  if (!v.IsObject() || !v.Has(key)) return nullptr;
  return &v.Get(key);
}

// An integer >= 0 (up to 2^53) from JSON: tinygltf keeps those over INT_MAX as doubles.
bool wholeNumber(const tinygltf::Value& v, uint64_t* out) {
  if (v.IsInt()) {
    if (v.GetNumberAsInt() < 0) return false;
    *out = uint64_t(v.GetNumberAsInt());
    return true;
  }
  if (!v.IsNumber()) return false;
  const double d = v.GetNumberAsDouble();
  if (!std::isfinite(d) || d < 0.0 || d > 9007199254740992.0 || std::floor(d) != d) return false;
  *out = uint64_t(d);
  return true;
}

class Decoder {
 public:
  Decoder(tinygltf::Model* m, const FallbackBuffers& fb, const LoadOptions& opt, std::vector<DecodedStream>* streams,
          std::vector<std::string>* warnings)
      : m_(*m),
        fallbacks_(fb),
        opt_(opt),
        streams_(streams),
        warnings_(warnings) {}

  uint64_t run() {
    decoded_view_.assign(m_.bufferViews.size(), false);
    for (size_t i = 0; i < m_.bufferViews.size(); ++i)
      if (m_.bufferViews[i].extensions.count(kMeshopt)) decodeMeshoptView(i);
    for (size_t i = 0; i < m_.bufferViews.size(); ++i) {
      const auto& v = m_.bufferViews[i];
      if (!decoded_view_[i] && v.buffer >= 0 && fallbacks_.count(size_t(v.buffer)))
        fail(idx("bufferViews", i) + ".buffer", "buffers[" + std::to_string(v.buffer) +
                                                    "] is an EXT_meshopt_compression fallback buffer, which only "
                                                    "compressed bufferViews may refer to");
    }
    for (size_t mi = 0; mi < m_.meshes.size(); ++mi)
      for (size_t pi = 0; pi < m_.meshes[mi].primitives.size(); ++pi)
        if (m_.meshes[mi].primitives[pi].extensions.count(kDraco)) decodeDracoPrimitive(mi, pi);
    resolveTextureSources();
    return decoded_;
  }

 private:
  uint64_t need(const tinygltf::Value& x, const char* key, const std::string& path) {
    const auto* v = member(x, key);
    uint64_t out = 0;
    if (!v || !wholeNumber(*v, &out)) fail(path + "." + key, std::string(key) + " must be an integer >= 0");
    return out;
  }

  void budget(uint64_t bytes, const std::string& path) {
    if (bytes > opt_.limits.decoded_bytes || decoded_ + bytes > opt_.limits.decoded_bytes)
      fail(path, "decoding it needs more than the decoded limit of " + mb(opt_.limits.decoded_bytes) +
                     " (raise it with --limit decoded=MB)");
    decoded_ += bytes;
  }

  // Capacity of a buffer for a bufferView: a fallback's declared length, else its data.
  uint64_t capacity(size_t buffer) const {
    auto it = fallbacks_.find(buffer);
    return it != fallbacks_.end() ? it->second : uint64_t(m_.buffers[buffer].data.size());
  }

  int appendBuffer(std::vector<unsigned char> data, const std::string& name) {
    tinygltf::Buffer b;
    b.name = name;
    b.data = std::move(data);
    m_.buffers.push_back(std::move(b));
    return int(m_.buffers.size() - 1);
  }

  void decodeMeshoptView(size_t i) {
    auto& view = m_.bufferViews[i];
    const std::string vpath = idx("bufferViews", i);
    const std::string path = vpath + ".extensions." + kMeshopt;
    const tinygltf::Value& x = view.extensions.at(kMeshopt);
    if (!x.IsObject()) fail(path, "must be an object");
    const uint64_t buffer = need(x, "buffer", path);
    const uint64_t offset = member(x, "byteOffset") ? need(x, "byteOffset", path) : 0;
    const uint64_t length = need(x, "byteLength", path);
    const uint64_t stride = need(x, "byteStride", path);
    const uint64_t count = need(x, "count", path);
    const auto* mode_v = member(x, "mode");
    const std::string mode = mode_v && mode_v->IsString() ? mode_v->Get<std::string>() : "";
    if (mode != "ATTRIBUTES" && mode != "TRIANGLES" && mode != "INDICES")
      fail(path + ".mode", "mode must be ATTRIBUTES, TRIANGLES or INDICES");
    const auto* filter_v = member(x, "filter");
    if (filter_v && !filter_v->IsString()) fail(path + ".filter", "filter must be a string");
    const std::string filter = filter_v ? filter_v->Get<std::string>() : "NONE";
    if (filter != "NONE" && filter != "OCTAHEDRAL" && filter != "QUATERNION" && filter != "EXPONENTIAL")
      fail(path + ".filter", "filter must be NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL, not '" + filter + "'");
    if (buffer >= m_.buffers.size())
      fail(path + ".buffer", "buffer index " + str(buffer) + " is out of range (the file has " + str(m_.buffers.size()) + ")");
    if (fallbacks_.count(size_t(buffer)))
      fail(path + ".buffer", "buffers[" + str(buffer) + "] is a fallback buffer, which holds no compressed data");
    const uint64_t size = m_.buffers[size_t(buffer)].data.size();
    if (length == 0) fail(path + ".byteLength", "byteLength must be at least 1");
    if (offset > size || length > size - offset)
      fail(path + ".byteLength", "the compressed data (offset " + str(offset) + ", length " + str(length) +
                                     ") does not fit in buffers[" + str(buffer) + "] (" + str(size) + " bytes)");
    if (count == 0 || count > std::numeric_limits<uint32_t>::max())
      fail(path + ".count", "count must be from 1 to 2^32 - 1");
    if (mode == "ATTRIBUTES") {
      if (stride == 0 || stride % 4 != 0 || stride > 256)
        fail(path + ".byteStride", "byteStride " + str(stride) + " is not a multiple of 4 from 4 to 256 (ATTRIBUTES)");
    } else {
      if (stride != 2 && stride != 4) fail(path + ".byteStride", "byteStride must be 2 or 4 for " + mode);
      if (filter != "NONE") fail(path + ".filter", "a filter applies to ATTRIBUTES only, not " + mode);
      if (mode == "TRIANGLES" && count % 3 != 0) fail(path + ".count", "count " + str(count) + " is not a multiple of 3 (TRIANGLES)");
    }
    if (filter == "OCTAHEDRAL" && stride != 4 && stride != 8)
      fail(path + ".byteStride", "the OCTAHEDRAL filter needs a byteStride of 4 or 8");
    if (filter == "QUATERNION" && stride != 8) fail(path + ".byteStride", "the QUATERNION filter needs a byteStride of 8");
    // EXPONENTIAL: a multiple of 4, as ATTRIBUTES already requires.
    if (view.byteStride != 0 && uint64_t(view.byteStride) != stride)
      fail(vpath + ".byteStride", "byteStride " + str(view.byteStride) + " differs from the extension's " + str(stride));
    const uint64_t decoded = count * stride;  // <= 2^32 * 256: no overflow
    if (uint64_t(view.byteLength) != decoded)
      fail(vpath + ".byteLength", "byteLength " + str(view.byteLength) + " is not the extension's count * byteStride (" +
                                      str(decoded) + ")");
    if (view.buffer < 0 || size_t(view.buffer) >= m_.buffers.size())
      fail(vpath + ".buffer", "buffer index " + std::to_string(view.buffer) + " is out of range");
    const uint64_t cap = capacity(size_t(view.buffer));
    if (view.byteOffset > cap || view.byteLength > cap - view.byteOffset)
      fail(vpath + ".byteLength", "bufferView (offset " + str(view.byteOffset) + ", length " + str(view.byteLength) +
                                      ") does not fit in buffers[" + std::to_string(view.buffer) + "] (" + str(cap) + " bytes)");
    budget(decoded, path);
    std::vector<unsigned char> out(size_t(decoded), 0);
    const unsigned char* src = m_.buffers[size_t(buffer)].data.data() + offset;
    int rc;
    if (mode == "ATTRIBUTES")
      rc = meshopt_decodeVertexBuffer(out.data(), size_t(count), size_t(stride), src, size_t(length));
    else if (mode == "TRIANGLES")
      rc = meshopt_decodeIndexBuffer(out.data(), size_t(count), size_t(stride), src, size_t(length));
    else
      rc = meshopt_decodeIndexSequence(out.data(), size_t(count), size_t(stride), src, size_t(length));
    if (rc != 0) fail(path, "the meshopt decoder rejects the " + mode + " data (error " + std::to_string(rc) + ")");
    if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), size_t(count), size_t(stride));
    else if (filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), size_t(count), size_t(stride));
    else if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), size_t(count), size_t(stride));
    view.buffer = appendBuffer(std::move(out), path);
    view.byteOffset = 0;
    decoded_view_[i] = true;
    streams_->push_back({kMeshopt, vpath, length, decoded});
  }

  struct Slot {
    int accessor;
    std::string path;  // the glTF path that names it
    int unique_id;  // -1 for the indices
  };

  void decodeDracoPrimitive(size_t mi, size_t pi) {
    tinygltf::Primitive& p = m_.meshes[mi].primitives[pi];
    const std::string ppath = idx("meshes", mi) + ".primitives[" + str(pi) + "]";
    const std::string path = ppath + ".extensions." + kDraco;
    const tinygltf::Value& x = p.extensions.at(kDraco);
    if (!x.IsObject()) fail(path, "must be an object");
    const uint64_t view_index = need(x, "bufferView", path);
    if (view_index >= m_.bufferViews.size())
      fail(path + ".bufferView", "bufferView index " + str(view_index) + " is out of range (the file has " +
                                     str(m_.bufferViews.size()) + ")");
    const tinygltf::BufferView view = m_.bufferViews[size_t(view_index)];  // a copy: views are appended below
    const std::string vpath = idx("bufferViews", size_t(view_index));
    if (view.buffer < 0 || size_t(view.buffer) >= m_.buffers.size())
      fail(vpath + ".buffer", "buffer index " + std::to_string(view.buffer) + " is out of range");
    const auto& data = m_.buffers[size_t(view.buffer)].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset || view.byteLength == 0)
      fail(vpath + ".byteLength", "bufferView (offset " + str(view.byteOffset) + ", length " + str(view.byteLength) +
                                      ") does not fit in buffers[" + std::to_string(view.buffer) + "] (" +
                                      str(data.size()) + " bytes)");
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES)
      fail(ppath + ".mode", "Draco primitives are decoded as triangle lists only (mode 4), not mode " + std::to_string(mode),
           LoadStatus::Unsupported);
    if (p.indices < 0)
      fail(ppath + ".indices", "a Draco primitive without indices (a point cloud) is not supported", LoadStatus::Unsupported);
    const auto* attrs = member(x, "attributes");
    if (!attrs || !attrs->IsObject()) fail(path + ".attributes", "attributes must be an object");
    // The indices first, then each attribute the stream holds, by unique id.
    std::vector<Slot> slots;
    slots.push_back({p.indices, ppath + ".indices", -1});
    for (const auto& name : attrs->Keys()) {
      const std::string apath = path + ".attributes." + name;
      uint64_t uid = 0;
      if (!wholeNumber(attrs->Get(name), &uid) || uid > uint64_t(std::numeric_limits<int>::max()))
        fail(apath, "a Draco attribute id must be an integer >= 0");
      auto it = p.attributes.find(name);
      if (it == p.attributes.end()) fail(apath, name + " is not among the primitive's attributes");
      slots.push_back({it->second, ppath + ".attributes." + name, int(uid)});
    }
    uint64_t points = 0, bytes = 0;
    std::vector<DracoRequest> requests;
    for (const Slot& s : slots) {
      if (s.accessor < 0 || size_t(s.accessor) >= m_.accessors.size())
        fail(s.path, "accessor index " + std::to_string(s.accessor) + " is out of range (the file has " +
                         str(m_.accessors.size()) + ")");
      const auto& a = m_.accessors[size_t(s.accessor)];
      const std::string apath = idx("accessors", size_t(s.accessor));
      const int n = componentCount(a.type), csize = componentSize(a.componentType);
      if (n == 0 || n > 4) fail(apath + ".type", "a Draco-decoded accessor must be SCALAR or VEC2 to VEC4 (used as " + s.path + ")");
      if (csize == 0) fail(apath + ".componentType", "unknown component type " + std::to_string(a.componentType));
      if (a.count < 1) fail(apath + ".count", "count must be at least 1");
      if (uint64_t(a.count) > opt_.limits.decoded_bytes)
        fail(apath + ".count", "count " + str(a.count) + " is over the decoded limit of " + mb(opt_.limits.decoded_bytes) +
                                   " (raise it with --limit decoded=MB)");
      if (a.sparse.isSparse) fail(apath + ".sparse", "a Draco-decoded accessor cannot be sparse (used as " + s.path + ")");
      if (s.unique_id < 0) {
        if (a.type != TINYGLTF_TYPE_SCALAR ||
            (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
             a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
             a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
          fail(apath, "indices must be SCALAR unsigned byte, short or int (used as " + s.path + ")");
        if (a.count % 3 != 0) fail(apath + ".count", "count " + str(a.count) + " is not a multiple of 3 (Draco triangles)");
      } else {
        if (points == 0) points = a.count;
        else if (a.count != points)
          fail(apath + ".count", "count " + str(a.count) + " differs from the other Draco attributes' " + str(points) +
                                     " (used as " + s.path + ")");
        requests.push_back({s.unique_id, a.componentType, n, a.normalized});
      }
      bytes += (uint64_t(a.count) * uint64_t(n) * uint64_t(csize) + 3) & ~uint64_t(3);  // count <= limit: no overflow
    }
    if (requests.empty()) fail(path + ".attributes", "the Draco extension lists no attribute");
    // The same stream decoded for another primitive into the same accessors: nothing to do.
    bool all_same = true, any_taken = false;
    for (const Slot& s : slots) {
      auto it = draco_owner_.find(s.accessor);
      const bool same = it != draco_owner_.end() && it->second == std::make_pair(view_index, s.unique_id);
      all_same = all_same && same;
      any_taken = any_taken || it != draco_owner_.end();
    }
    if (all_same) return;
    if (any_taken)
      for (const Slot& s : slots)
        if (draco_owner_.count(s.accessor) && draco_owner_[s.accessor] != std::make_pair(view_index, s.unique_id))
          fail(s.path, "accessors[" + std::to_string(s.accessor) + "] is already filled from another Draco stream");
    budget(bytes, path);
    const auto& ia = m_.accessors[size_t(p.indices)];
    std::string err;
    const DracoApi* api = moduleApi<DracoApi>(&err);
    if (!api) fail(path, err);
    DracoResult result;
    std::string reason;
    if (!api->decode(data.data() + view.byteOffset, view.byteLength, points, ia.count / 3, requests, &result, &reason))
      fail(path, reason);
    if (result.points != points)
      fail(path, "the Draco mesh has " + str(result.points) + " points, the accessors declare " + str(points));
    if (result.faces * 3 != ia.count)
      fail(path, "the Draco mesh has " + str(result.faces) + " triangles, indices accessors[" + std::to_string(p.indices) +
                     "] declares " + str(ia.count) + " indices");
    // One new buffer for the primitive: the indices, then each attribute, 4-byte aligned.
    std::vector<unsigned char> out(size_t(bytes), 0);
    size_t at = 0;
    const int buffer = int(m_.buffers.size());
    auto place = [&](int accessor, size_t length) {
      tinygltf::BufferView v;
      v.buffer = buffer;
      v.byteOffset = at;
      v.byteLength = length;
      m_.bufferViews.push_back(v);
      auto& a = m_.accessors[size_t(accessor)];
      a.bufferView = int(m_.bufferViews.size() - 1);
      a.byteOffset = 0;
      at += (length + 3) & ~size_t(3);
    };
    {
      const int isize = componentSize(ia.componentType);
      const uint64_t max_index = isize == 1 ? 0xff : isize == 2 ? 0xffff
                                                                : 0xffffffffu;
      for (size_t k = 0; k < result.indices.size(); ++k) {
        const uint32_t v = result.indices[k];
        if (v >= points || v > max_index)
          fail(path, "the Draco mesh's index " + str(v) + " at position " + str(k) + " does not fit accessors[" +
                         std::to_string(p.indices) + "] (" + str(points) + " points)");
        std::memcpy(out.data() + at + k * size_t(isize), &v, size_t(isize));  // little-endian host
      }
      place(p.indices, result.indices.size() * size_t(isize));
    }
    for (size_t r = 0; r < requests.size(); ++r) {
      const auto& src = result.attributes[r];
      std::memcpy(out.data() + at, src.data(), src.size());
      place(slots[r + 1].accessor, src.size());
    }
    appendBuffer(std::move(out), path);
    for (const Slot& s : slots) draco_owner_[s.accessor] = {view_index, s.unique_id};
    streams_->push_back({kDraco, ppath, view.byteLength, bytes});
  }

  // EXT_texture_webp's source replaces the fallback `source`; KHR_texture_basisu is not
  // decoded, so its texture keeps its fallback (validate.cpp warns once).
  void resolveTextureSources() {
    for (size_t i = 0; i < m_.textures.size(); ++i) {
      auto& t = m_.textures[i];
      const std::string tpath = idx("textures", i);
      auto it = t.extensions.find(kWebp);
      if (it != t.extensions.end()) {
        const std::string xpath = tpath + ".extensions." + kWebp;
        if (!it->second.IsObject()) fail(xpath, "must be an object");
        const uint64_t source = need(it->second, "source", xpath);
        if (source >= m_.images.size())
          fail(xpath + ".source", "image index " + str(source) + " is out of range (the file has " + str(m_.images.size()) + ")");
        t.source = int(source);
        continue;
      }
      if (t.extensions.count(kBasisu) && t.source < 0)
        warnings_->push_back(tpath + ": its only image is KHR_texture_basisu (KTX2), which is not decoded; it is not drawn");
    }
  }

  tinygltf::Model& m_;
  const FallbackBuffers& fallbacks_;
  const LoadOptions& opt_;
  std::vector<DecodedStream>* streams_;
  std::vector<std::string>* warnings_;
  std::vector<bool> decoded_view_;
  std::map<int, std::pair<uint64_t, int>> draco_owner_;  // accessor -> (bufferView, unique id)
  uint64_t decoded_ = 0;
};

}  // namespace

uint64_t decodeCompressed(tinygltf::Model* m, const FallbackBuffers& fallbacks, const LoadOptions& options,
                          std::vector<DecodedStream>* streams, std::vector<std::string>* warnings) {
  return Decoder(m, fallbacks, options, streams, warnings).run();
}

}  // namespace gp::detail
