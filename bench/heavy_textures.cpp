// Writes a stand-in for a scanned-asset model such as DamagedHelmet: one primitive (a UV
// sphere, 128 x 64 segments) with five 2048 x 2048 JPEG images (base colour, normal,
// metallic-roughness, occlusion, emissive), for bench/whole_process_bench.sh when the real
// model is not at hand.
//   heavy_textures OUT_DIR [SIZE]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "image/image.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: heavy_textures OUT_DIR [SIZE]\n");
    return 1;
  }
  const std::string dir = argv[1];
  const int size = argc > 2 ? std::atoi(argv[2]) : 2048;
  std::filesystem::create_directories(dir);
  const int seg = 128, rings = 64;
  std::vector<float> pos, nrm, uv;
  std::vector<uint32_t> idx;
  const double pi = 3.14159265358979323846;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= seg; ++s) {
      const double th = pi * r / rings, ph = 2 * pi * s / seg;
      const double x = std::sin(th) * std::cos(ph), y = std::cos(th), z = -std::sin(th) * std::sin(ph);
      for (double v : {x, y, z}) pos.push_back(float(v)), nrm.push_back(float(v));
      uv.push_back(float(s) / seg);
      uv.push_back(float(r) / rings);
    }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < seg; ++s) {
      const uint32_t a = uint32_t(r * (seg + 1) + s), b = a + uint32_t(seg + 1);
      for (uint32_t v : {a, b, a + 1, a + 1, b, b + 1}) idx.push_back(v);
    }
  std::ofstream bin(dir + "/heavy.bin", std::ios::binary);
  auto put = [&](const auto& v) { bin.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof v[0])); };
  put(pos), put(nrm), put(uv), put(idx);
  bin.close();
  const char* names[5] = {"base_color", "normal", "metallic_roughness", "occlusion", "emissive"};
  std::vector<uint8_t> px(size_t(size) * size_t(size) * 3);
  for (int k = 0; k < 5; ++k) {
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        uint8_t* p = &px[(size_t(y) * size_t(size) + size_t(x)) * 3];
        const double u = double(x) / size, v = double(y) / size;
        if (k == 1) {
          // Bumps: a normal tilted by a sine field.
          const double dx = 0.3 * std::sin(2 * pi * 24 * u), dy = 0.3 * std::sin(2 * pi * 12 * v);
          const double l = std::sqrt(dx * dx + dy * dy + 1);
          p[0] = uint8_t(std::lround((dx / l * 0.5 + 0.5) * 255));
          p[1] = uint8_t(std::lround((dy / l * 0.5 + 0.5) * 255));
          p[2] = uint8_t(std::lround((1 / l * 0.5 + 0.5) * 255));
        } else {
          // Detail at every scale: a checker of 64 squares with fine stripes and a gradient.
          const bool c = (int(u * 64) + int(v * 64)) % 2 == 0;
          const double stripe = 0.5 + 0.5 * std::sin(2 * pi * 300 * (u + 0.3 * v));
          p[0] = uint8_t(std::lround(255 * (c ? 0.8 : 0.2) * (0.6 + 0.4 * stripe)));
          p[1] = uint8_t(std::lround(255 * u * (0.5 + 0.5 * stripe)));
          p[2] = uint8_t(std::lround(255 * v * (c ? 1.0 : 0.5)));
        }
      }
    std::string err;
    if (!gp::writeImage(dir + "/" + names[k] + ".jpg", size, size, 3, px.data(), &err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 1;
    }
  }
  const size_t nv = pos.size() / 3, np = pos.size() * 4, nn = nrm.size() * 4, nu = uv.size() * 4, ni = idx.size() * 4;
  std::ofstream g(dir + "/heavy.gltf");
  g << "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}], \"nodes\": [{\"mesh\": 0}],\n"
    << "\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0, \"NORMAL\": 1, \"TEXCOORD_0\": 2}, \"indices\": 3, \"material\": 0}]}],\n"
    << "\"materials\": [{\"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0}, \"metallicRoughnessTexture\": {\"index\": 2}},"
    << " \"normalTexture\": {\"index\": 1}, \"occlusionTexture\": {\"index\": 3}, \"emissiveTexture\": {\"index\": 4}, \"emissiveFactor\": [1, 1, 1]}],\n"
    << "\"textures\": [";
  for (int k = 0; k < 5; ++k) g << (k ? ", " : "") << "{\"source\": " << k << "}";
  g << "],\n\"images\": [";
  for (int k = 0; k < 5; ++k) g << (k ? ", " : "") << "{\"uri\": \"" << names[k] << ".jpg\"}";
  g << "],\n\"buffers\": [{\"uri\": \"heavy.bin\", \"byteLength\": " << np + nn + nu + ni << "}],\n"
    << "\"bufferViews\": [{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": " << np << "}, {\"buffer\": 0, \"byteOffset\": " << np
    << ", \"byteLength\": " << nn << "}, {\"buffer\": 0, \"byteOffset\": " << np + nn << ", \"byteLength\": " << nu
    << "}, {\"buffer\": 0, \"byteOffset\": " << np + nn + nu << ", \"byteLength\": " << ni << "}],\n"
    << "\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": " << nv
    << ", \"type\": \"VEC3\", \"min\": [-1, -1, -1], \"max\": [1, 1, 1]}, {\"bufferView\": 1, \"componentType\": 5126, \"count\": " << nv
    << ", \"type\": \"VEC3\"}, {\"bufferView\": 2, \"componentType\": 5126, \"count\": " << nv
    << ", \"type\": \"VEC2\"}, {\"bufferView\": 3, \"componentType\": 5125, \"count\": " << idx.size() << ", \"type\": \"SCALAR\"}]}\n";
  return 0;
}
