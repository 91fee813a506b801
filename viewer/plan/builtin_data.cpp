// The data gp_bake_builtin computed at build time (builtin_sky.h), embedded in the binary's
// read-only data: GP_BUILTIN_BLOB names its file.
#include <cstring>

#include "builtin_sky.h"
#include "environment/prefilter.h"

// The file, as it is, between two symbols; 16-byte aligned for the floats and doubles.
asm(".section .rodata\n"
    ".balign 16\n"
    ".globl gp_builtin_blob_begin\n"
    "gp_builtin_blob_begin:\n"
    ".incbin \"" GP_BUILTIN_BLOB "\"\n"
    ".globl gp_builtin_blob_end\n"
    "gp_builtin_blob_end:\n"
    ".previous\n");
extern "C" const unsigned char gp_builtin_blob_begin[];
extern "C" const unsigned char gp_builtin_blob_end[];

namespace gp {
namespace {

// A reader of the blob that refuses to run past its end.
struct Reader {
  const unsigned char* p = gp_builtin_blob_begin;
  const unsigned char* end = gp_builtin_blob_end;
  bool skip(size_t n) {
    if (size_t(end - p) < n) return false;
    p += n;
    return true;
  }
  bool read(void* out, size_t n) {
    if (size_t(end - p) < n) return false;
    std::memcpy(out, p, n);
    return skip(n);
  }
};

// The header, when it is this build's; the reader past it and the level sizes.
bool readHeader(Reader* r, BuiltinBlobHeader* h, std::vector<int32_t>* sizes) {
  const PrefilterOptions defaults;
  if (!r->read(h, sizeof *h) || std::memcmp(h->magic, kBuiltinBlobMagic, sizeof h->magic) != 0) return false;
  if (h->bake_face_size != kBuiltinFaceSize || h->prefilter_face_size != defaults.face_size ||
      h->prefilter_levels != defaults.levels || h->prefilter_samples != defaults.samples || h->sh_version != kShVersion ||
      h->brdf_size != kBrdfTableSize || h->brdf_samples != kBrdfTableSamples || h->level_count < 1 || h->level_count > 16)
    return false;
  sizes->resize(size_t(h->level_count));
  if (!r->read(sizes->data(), sizes->size() * sizeof(int32_t))) return false;
  for (int32_t s : *sizes)
    if (s < 1 || s > kBuiltinFaceSize) return false;
  return true;
}

// Past the levels.
bool skipLevels(Reader* r, const std::vector<int32_t>& sizes) {
  for (int32_t s : sizes)
    if (!r->skip(size_t(s) * size_t(s) * 3 * sizeof(float) * 6)) return false;
  return true;
}

}  // namespace

bool embeddedBuiltinSky(std::vector<std::array<Image, 6>>* levels, std::array<glm::dvec3, 9>* sh) {
  Reader r;
  BuiltinBlobHeader h;
  std::vector<int32_t> sizes;
  if (!readHeader(&r, &h, &sizes)) return false;
  std::vector<std::array<Image, 6>> out(sizes.size());
  for (size_t l = 0; l < sizes.size(); ++l)
    for (Image& face : out[l]) {
      face = Image::floats(sizes[l], sizes[l], 3);
      if (!r.read(face.pixelsf.data(), face.pixelsf.size() * sizeof(float))) return false;
    }
  std::array<glm::dvec3, 9> coefficients;
  static_assert(sizeof coefficients == 27 * sizeof(double));
  if (!r.read(coefficients.data(), sizeof coefficients)) return false;
  *levels = std::move(out);
  *sh = coefficients;
  return true;
}

bool embeddedBrdfTable(BrdfTable* table) {
  Reader r;
  BuiltinBlobHeader h;
  std::vector<int32_t> sizes;
  if (!readHeader(&r, &h, &sizes) || !skipLevels(&r, sizes) || !r.skip(27 * sizeof(double))) return false;
  BrdfTable t;
  t.size = kBrdfTableSize;
  t.ab.resize(size_t(t.size) * size_t(t.size) * 2);
  if (!r.read(t.ab.data(), t.ab.size() * sizeof(float)) || r.p != r.end) return false;
  *table = std::move(t);
  return true;
}

}  // namespace gp
