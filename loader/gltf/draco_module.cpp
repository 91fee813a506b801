// gltf-preview-draco.so: the KHR_draco_mesh_compression decoder over libdraco, opened only
// for files that use the extension (codec_modules.h). Reads Draco's mesh, checks its counts
// against the ones the glTF declares, and converts each requested attribute to the
// accessor's component type with Draco's own conversion (dequantized positions as float,
// normalized integers kept as stored).
#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <cstring>
#include <memory>
#include <new>

#include "codec_modules.h"

namespace gp::detail {
namespace {

template <typename T>
bool convertAttribute(const draco::Mesh& mesh, const draco::PointAttribute& att, int components,
                      std::vector<uint8_t>* out) {
  const uint64_t points = mesh.num_points();
  out->assign(size_t(points) * size_t(components) * sizeof(T), 0);
  T value[16];
  for (uint32_t p = 0; p < points; ++p) {
    const draco::AttributeValueIndex avi = att.mapped_index(draco::PointIndex(p));
    if (avi.value() >= att.size()) return false;
    if (!att.ConvertValue<T>(avi, int8_t(components), value)) return false;
    std::memcpy(out->data() + size_t(p) * size_t(components) * sizeof(T), value, size_t(components) * sizeof(T));
  }
  return true;
}

bool convert(const draco::Mesh& mesh, const draco::PointAttribute& att, const DracoRequest& r,
             std::vector<uint8_t>* out) {
  switch (r.component_type) {
    case 5120: return convertAttribute<int8_t>(mesh, att, r.components, out);
    case 5121: return convertAttribute<uint8_t>(mesh, att, r.components, out);
    case 5122: return convertAttribute<int16_t>(mesh, att, r.components, out);
    case 5123: return convertAttribute<uint16_t>(mesh, att, r.components, out);
    case 5125: return convertAttribute<uint32_t>(mesh, att, r.components, out);
    case 5126: return convertAttribute<float>(mesh, att, r.components, out);
    default: return false;
  }
}

bool decodeImpl(const uint8_t* data, size_t size, uint64_t max_points, uint64_t max_faces,
                const std::vector<DracoRequest>& requests, DracoResult* out, std::string* reason) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok()) {
    *reason = "not a Draco stream (" + type.status().error_msg_string() + ")";
    return false;
  }
  if (type.value() != draco::TRIANGULAR_MESH) {
    *reason = "the Draco stream is a point cloud, not a triangle mesh";
    return false;
  }
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    *reason = "Draco cannot decode the mesh (" + decoded.status().error_msg_string() + ")";
    return false;
  }
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  const uint64_t points = mesh->num_points(), faces = mesh->num_faces();
  if (points > max_points || faces > max_faces) {
    *reason = "the Draco mesh has " + std::to_string(points) + " points and " + std::to_string(faces) +
              " triangles, more than the accessors declare (" + std::to_string(max_points) + " and " +
              std::to_string(max_faces) + ")";
    return false;
  }
  DracoResult result;
  result.points = points;
  result.faces = faces;
  result.indices.resize(size_t(faces) * 3);
  for (uint32_t f = 0; f < faces; ++f) {
    const auto& face = mesh->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) result.indices[size_t(f) * 3 + size_t(k)] = face[size_t(k)].value();
  }
  result.attributes.resize(requests.size());
  for (size_t i = 0; i < requests.size(); ++i) {
    const DracoRequest& r = requests[i];
    const draco::PointAttribute* att = mesh->GetAttributeByUniqueId(uint32_t(r.unique_id));
    if (!att) {
      *reason = "the Draco mesh has no attribute of unique id " + std::to_string(r.unique_id);
      return false;
    }
    if (int(att->num_components()) != r.components) {
      *reason = "the Draco attribute of unique id " + std::to_string(r.unique_id) + " has " +
                std::to_string(int(att->num_components())) + " components, the accessor " + std::to_string(r.components);
      return false;
    }
    if (!convert(*mesh, *att, r, &result.attributes[i])) {
      *reason = "the Draco attribute of unique id " + std::to_string(r.unique_id) +
                " does not convert to the accessor's component type";
      return false;
    }
  }
  *out = std::move(result);
  return true;
}

bool decode(const uint8_t* data, size_t size, uint64_t max_points, uint64_t max_faces,
            const std::vector<DracoRequest>& requests, DracoResult* out, std::string* reason) {
  try {
    return decodeImpl(data, size, max_points, max_faces, requests, out, reason);
  } catch (const std::bad_alloc&) {
    *reason = "Draco ran out of memory";
    return false;
  }
}

}  // namespace
}  // namespace gp::detail

extern "C" __attribute__((visibility("default"))) const gp::detail::DracoApi* gp_draco_api() {
  static const gp::detail::DracoApi api = {gp::detail::DracoApi::module.version, gp::detail::decode};
  return &api;
}
