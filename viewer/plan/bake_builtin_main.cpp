// gp_bake_builtin OUT: what pbr reads of the built-in sky (its prefiltered levels with the
// prefilter's defaults, its nine irradiance coefficients) and the split-sum BRDF table,
// computed once at build time and written in the layout of builtin_sky.h, which the build
// embeds in the binary (builtin_data.cpp). The same functions compute them at run time where
// nothing is embedded; tests/unit/pbr_sh9_test.cpp checks that the two agree.
#include <cstdio>
#include <cstring>
#include <fstream>

#include "builtin_sky.h"
#include "environment/prefilter.h"
#include "environment/sh9.h"

int main(int argc, char** argv) {
  using namespace gp;
  if (argc != 2) {
    std::fprintf(stderr, "usage: gp_bake_builtin OUT\n");
    return 2;
  }
  Environment env;
  env.faces = bakeBuiltinEnvironment(kBuiltinFaceSize);
  const PrefilterOptions po;  // no cache: computed here
  PrefilterInfo info;
  prefilterEnvironment(&env, po, &info);
  for (const auto& level : env.rough_levels)
    for (const Image& face : level)
      if (!face.isFloat() || face.channels != 3 || face.width != face.height || face.width != level[0].width) {
        std::fprintf(stderr, "gp_bake_builtin: the prefilter gave a level of another layout\n");
        return 1;
      }
  const SH9 sh = projectIrradianceSH(env.faces);
  const BrdfTable table = computeBrdfTable();
  BuiltinBlobHeader h{};
  std::memcpy(h.magic, kBuiltinBlobMagic, sizeof h.magic);
  h.bake_face_size = kBuiltinFaceSize;
  h.prefilter_face_size = po.face_size;
  h.prefilter_levels = po.levels;
  h.prefilter_samples = po.samples;
  h.level_count = int32_t(env.rough_levels.size());
  h.sh_version = kShVersion;
  h.brdf_size = table.size;
  h.brdf_samples = kBrdfTableSamples;
  std::ofstream out(argv[1], std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(&h), sizeof h);
  for (const auto& level : env.rough_levels) {
    const int32_t size = level[0].width;
    out.write(reinterpret_cast<const char*>(&size), sizeof size);
  }
  for (const auto& level : env.rough_levels)
    for (const Image& face : level)
      out.write(reinterpret_cast<const char*>(face.pixelsf.data()), std::streamsize(face.pixelsf.size() * sizeof(float)));
  out.write(reinterpret_cast<const char*>(sh.data()), sizeof sh);
  out.write(reinterpret_cast<const char*>(table.ab.data()), std::streamsize(table.ab.size() * sizeof(float)));
  out.close();
  if (!out) {
    std::fprintf(stderr, "gp_bake_builtin: cannot write %s\n", argv[1]);
    return 1;
  }
  return 0;
}
