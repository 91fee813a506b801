// The light path of the image module: PNG through libpng and JPEG through libjpeg-turbo
// (image_codecs.h), both maintained for hostile input; everything else (Radiance HDR, EXR,
// TIFF, comparison) through the OpenImageIO module, opened on first use (image_oiio.h).
#include "image/image.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <utility>

#include "codec_modules.h"
#include "extension.h"
#include "image/image_codecs.h"
#include "image/image_oiio.h"
#include "module_open.h"

namespace gp {
namespace fs = std::filesystem;
namespace {

// Encoded images carry no reliable name, so the format is sniffed from the signature.
const char* formatExtension(const std::vector<uint8_t>& b) {
  auto starts = [&](const char* sig, size_t n) { return b.size() >= n && std::memcmp(b.data(), sig, n) == 0; };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "png";
  if (starts("\xff\xd8\xff", 3)) return "jpg";
  if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6)) return "hdr";
  if (starts("\x76\x2f\x31\x01", 4)) return "exr";
  if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 && std::memcmp(b.data() + 8, "WEBP", 4) == 0) return "webp";
  return nullptr;
}

bool readWholeFile(const std::string& path, std::vector<uint8_t>* out, std::string* err) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in ? std::streamoff(in.tellg()) : -1;
  if (size < 0) {
    *err = path + ": cannot open the file";
    return false;
  }
  in.seekg(0);
  out->resize(size_t(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(out->data()), size)) {
    *err = path + ": cannot read the file";
    return false;
  }
  return true;
}

// libdeflate's level for PNG output: size against time in docs/performance.md.
constexpr int kPngLevel = 1;

bool light(const char* ext) { return std::strcmp(ext, "png") == 0 || std::strcmp(ext, "jpg") == 0; }
bool webp(const char* ext) { return std::strcmp(ext, "webp") == 0; }

}  // namespace

namespace {
// The WebP module (EXT_texture_webp): the header, or the decode after the pixels limit.
bool webpProbe(const std::vector<uint8_t>& bytes, const std::string& what, ImageProbe* out, std::string* err) {
  const detail::WebpApi* api = detail::moduleApi<detail::WebpApi>(err);
  if (!api) {
    *err = what + ": " + *err;
    return false;
  }
  std::string reason;
  if (!api->header(bytes.data(), bytes.size(), &out->width, &out->height, &out->channels, &reason)) {
    *err = what + ": cannot read the header of the webp image (" + reason + ")";
    return false;
  }
  out->is_float = false;
  return true;
}

bool webpDecode(const std::vector<uint8_t>& bytes, const std::string& what, Image* out, std::string* err,
                uint64_t max_pixels) {
  ImageProbe probe;
  if (!webpProbe(bytes, what, &probe, err)) return false;
  if (uint64_t(probe.width) * uint64_t(probe.height) > max_pixels) {
    *err = what + ": " + codec::overPixelsLimit(probe.width, probe.height, max_pixels);
    return false;
  }
  Image img;
  std::string reason;
  if (!detail::moduleApi<detail::WebpApi>(err)->decode(bytes.data(), bytes.size(), max_pixels, &img.width, &img.height, &img.channels,
                                                       &img.pixels8, &reason)) {
    *err = what + ": cannot decode the webp image (" + reason + ")";
    return false;
  }
  img.srgb = out->srgb;
  *out = std::move(img);
  return true;
}

// The OpenImageIO module for what the light path lacks; nullptr + `err` (naming `what`).
const OiioApi* heavy(const std::string& what, std::string* err) {
  const OiioApi* api = detail::moduleApi<OiioApi>(err);
  if (!api) *err = namedMessage(what, *err);
  return api;
}

// OpenEXR reads each header attribute's claimed size before the bytes it sizes: one unknown
// attribute claiming 2 GB in a 280-byte file was a 2 GB allocation inside the probe (a fuzz
// finding, docs/fuzzing.md). The header walk here (every part's attributes: name, type, a
// 32-bit size, the value) runs before OpenImageIO sees the bytes and refuses:
// - a size past the end of the file;
// - a value whose size is not the one OpenEXR's reader takes from the stream: the fixed-size
//   types, a channel list (read up to its empty name, whatever its size says), a float
//   vector (whole floats), a string vector (lengths and strings) and a preview (8 bytes and
//   its pixels). OpenEXR goes on from where its reader stopped, so a wrong size
//   would make this walk and OpenEXR read different attributes (a second fuzz finding: a
//   channel list whose size swallowed the attributes after it, the tiles among them);
// - an image (or a part of a multi-part file) whose chunks (scanline blocks or tiles) need
//   more than 64 MiB of buffer each (64 times the file's size, up to 1 GiB, for a larger
//   file), or a single part whose offset table, 8 bytes a chunk,
//   would not fit in the file. OpenEXR allocates about three chunks' worth per line buffer
//   from the header alone, two line buffers per thread of its pool: a 181-byte file claiming
//   16 777 210 x 4 pixels (and no compression attribute, so ZIP's 16 lines a chunk) took
//   25 GB of address space in the probe with OpenEXR's default two threads, 13 GB with one
//   (the module gives it none, image_oiio.cpp).
// What else is wrong with a header is OpenEXR's to say.
namespace exr {
// A chunk's bytes may reach 64 MiB, or 64 times the file's size up to 1 GiB: a large file
// may carry large chunks (a multi-layer render in DWAB's 256-line blocks), a small one that
// claims them is a decompression bomb or a lie.
uint64_t maxChunkBytes(size_t file_bytes) {
  return std::clamp<uint64_t>(uint64_t(file_bytes) * 64, uint64_t(64) << 20, uint64_t(1) << 30);
}

// a * b, or UINT64_MAX where that does not fit.
uint64_t saturatingProduct(uint64_t a, uint64_t b) { return b != 0 && a > UINT64_MAX / b ? UINT64_MAX : a * b; }

// The bytes OpenEXR 3.1's reader takes for a type of fixed size; 0 for the others.
int fixedSize(const std::string& type) {
  static const std::pair<const char*, int> kSizes[] = {
      {"box2i", 16},    {"box2f", 16}, {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
      {"double", 8},    {"envmap", 1}, {"float", 4},           {"int", 4},         {"keycode", 28},
      {"lineOrder", 1}, {"m33f", 36},  {"m33d", 72},           {"m44f", 64},       {"m44d", 128},
      {"rational", 8},  {"tiledesc", 9}, {"timecode", 8},      {"v2i", 8},         {"v2f", 8},
      {"v2d", 16},      {"v3i", 12},   {"v3f", 12},            {"v3d", 24}};
  for (const auto& [name, size] : kSizes)
    if (type == name) return size;
  return 0;
}

// Scanlines per chunk of each compression (OpenEXR's table; 0 for an unknown one, which
// OpenEXR refuses itself).
int linesPerChunk(int compression) {
  static const int kLines[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
  return compression >= 0 && compression < 10 ? kLines[compression] : 0;
}
}  // namespace exr

bool exrClaimsFit(const std::vector<uint8_t>& b, std::string* reason) {
  const size_t n = b.size();
  if (n < 8) return true;
  auto le32 = [&](size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
  };
  const uint32_t version = le32(4);
  const bool multipart = (version & 0x1000u) != 0;
  size_t pos = 8;
  // A NUL-terminated string of at most 255 characters at `at`; false where none ends there.
  auto str = [&](size_t* at, size_t end, std::string* out) {
    for (size_t k = *at; k < end && k < *at + 256; ++k)
      if (b[k] == 0) {
        out->assign(reinterpret_cast<const char*>(b.data() + *at), k - *at);
        *at = k + 1;
        return true;
      }
    return false;
  };
  auto refuse = [&](std::string name, const std::string& what) {
    for (char& c : name)
      if (c < 0x20 || c > 0x7e) c = '?';  // the message stays one printable line
    *reason = "header attribute '" + name + "' " + what;
    return false;
  };
  for (;;) {  // each header (one, or a multi-part file's until an empty one)
    if (multipart && pos < n && b[pos] == 0) return true;
    // What the chunk checks need from this header: the data window (64 x 64) and the
    // compression (ZIP) as OpenEXR's default header has them where none is named, the bytes
    // per pixel of its channels, the tiles and whether the part is tiled.
    int32_t window[4] = {0, 0, 63, 63};  // OpenEXR's default header's, where the file names none
    uint64_t pixel_bytes = 0;
    int compression = 3;
    uint32_t tile[2] = {0, 0};
    // A multi-part or deep ("non-image", bit 11) file says per header, by its type attribute,
    // whether the part is tiled (OpenEXR's writer sets bit 9 for a single-part tiled image
    // only).
    const bool typed = multipart || (version & 0x800u) != 0;
    bool tiled = !typed && (version & 0x200u) != 0;
    for (;;) {  // each attribute, until the header's terminating NUL
      std::string name, type;
      if (!str(&pos, n, &name)) return true;
      if (name.empty()) break;
      if (!str(&pos, n, &type) || n - pos < 4) return true;
      const int32_t size = int32_t(le32(pos));
      pos += 4;
      if (size < 0 || size_t(size) > n - pos)
        return refuse(name, "claims " + std::to_string(size) + " bytes, past the end of the file");
      const size_t value = pos, end = pos + size_t(size);
      size_t taken = size_t(size);  // what OpenEXR's reader takes from the stream
      if (const int fixed = exr::fixedSize(type)) {
        taken = size_t(fixed);
      } else if (type == "chlist") {
        const std::string overrun = "has a channel list that runs past its " + std::to_string(size) + " bytes";
        size_t at = value;
        uint64_t bytes = 0;
        for (std::string channel;;) {
          if (!str(&at, end, &channel)) return refuse(name, overrun);
          if (channel.empty()) break;
          if (end - at < 16) return refuse(name, overrun);
          // UINT, HALF, FLOAT: OpenEXR reads any number here, and OpenImageIO aborts on the
          // rest (an assertion in its pixel type conversion).
          const uint32_t pixel_type = le32(at);
          if (pixel_type > 2) return refuse(name, "has a channel of pixel type " + std::to_string(pixel_type));
          bytes += pixel_type == 1 ? 2 : 4;
          at += 16;
        }
        taken = at - value;
        // The image's; another name is an unknown attribute. OpenEXR adds a repeated list to
        // the first, so the bytes add up.
        if (name == "channels") pixel_bytes += bytes;
      } else if (type == "floatvector") {
        taken = size_t(size) & ~size_t(3);  // whole floats only; the rest is the next attribute's
      } else if (type == "stringvector") {
        // Each string: its 32-bit length, then its bytes; OpenEXR reads while it is inside the size.
        const std::string overrun = "has a string vector that runs past its " + std::to_string(size) + " bytes";
        for (size_t at = value; at < end;) {
          if (end - at < 4) return refuse(name, overrun);
          const uint32_t length = le32(at);
          if (length > end - at - 4) return refuse(name, overrun);
          at += 4 + size_t(length);
        }
      } else if (type == "preview") {
        const uint64_t pixels = size < 8 ? 0 : uint64_t(le32(value)) * le32(value + 4);  // below 2^64
        if (size < 8 || pixels > (uint64_t(size) - 8) / 4)
          return refuse(name, "is a preview larger than its " + std::to_string(size) + " bytes");
        taken = size_t(8 + 4 * pixels);
      }
      if (taken != size_t(size))
        return refuse(name, "of type " + type + " holds " + std::to_string(taken) + " bytes, not the " +
                                std::to_string(size) + " it claims");
      if (name == "dataWindow" && type == "box2i") {
        for (int k = 0; k < 4; ++k) window[k] = int32_t(le32(value + 4 * size_t(k)));
      } else if (name == "compression" && type == "compression") {
        compression = b[value];
      } else if (name == "tiles" && type == "tiledesc") {
        tile[0] = le32(value), tile[1] = le32(value + 4);
      } else if (name == "type" && type == "string" && typed) {
        const std::string part(reinterpret_cast<const char*>(b.data() + value), size_t(size));
        tiled = part == "tiledimage" || part == "deeptile";
      }
      pos = end;
    }
    // The chunk: a tile, or a block of scanlines across the window (OpenEXR sizes its line
    // buffers for the compression's whole block, however few lines the image has).
    if (window[2] >= window[0] && window[3] >= window[1]) {  // else OpenEXR's to refuse
      const uint64_t width = uint64_t(int64_t(window[2]) - window[0] + 1);
      const uint64_t height = uint64_t(int64_t(window[3]) - window[1] + 1);
      uint64_t texels = 0, chunks = 0;
      if (tiled && tile[0] > 0 && tile[1] > 0) {
        texels = uint64_t(tile[0]) * tile[1];
        // Level 0 alone: at least that many.
        chunks = exr::saturatingProduct((width + tile[0] - 1) / tile[0], (height + tile[1] - 1) / tile[1]);
      } else if (!tiled && exr::linesPerChunk(compression) > 0) {
        const uint64_t lines = uint64_t(exr::linesPerChunk(compression));
        texels = width * lines;
        chunks = (height + lines - 1) / lines;
      }
      const uint64_t texel_bytes = std::max<uint64_t>(pixel_bytes, 1);
      const uint64_t cap = exr::maxChunkBytes(n);
      const char* sized_by = tiled ? "tiles" : "dataWindow";  // the attribute the message names
      if (texels > cap / texel_bytes)
        return refuse(sized_by,
                      "asks for chunks of " + std::to_string(texels) + " texels of " + std::to_string(texel_bytes) +
                          " bytes, more than the " + std::to_string(cap >> 20) + " MiB a chunk of a " +
                          std::to_string(n) + "-byte file may have");
      // A single part's offset table follows its header (a multi-part file's follow them all).
      if (!multipart && chunks > (n - pos) / 8)
        return refuse(sized_by, "asks for " + std::to_string(chunks) + " chunks, whose offsets alone would not fit in the file");
    }
    if (!multipart) return true;
  }
}

// exrClaimsFit for an EXR (`doing`: "cannot decode" or "cannot read the header of"): true,
// with `err` set, where its header claims more than the file holds; false for other formats.
bool exrClaimsRefused(const std::vector<uint8_t>& bytes, const char* ext, const std::string& what,
                      const char* doing, std::string* err) {
  std::string reason;
  if (std::strcmp(ext, "exr") != 0 || exrClaimsFit(bytes, &reason)) return false;
  *err = namedMessage(what, std::string(doing) + " the exr image (" + reason + ")");
  return true;
}
}  // namespace

bool decodeImage(const std::vector<uint8_t>& bytes, const std::string& what, Image* out, std::string* err,
                 uint64_t max_pixels, ChannelRun keep) {
  const char* ext = formatExtension(bytes);
  if (!ext) {
    *err = namedMessage(what, "not a PNG, JPEG, WebP, HDR or EXR image");
    return false;
  }
  if (webp(ext)) return webpDecode(bytes, what, out, err, max_pixels);
  if (!light(ext)) {
    if (exrClaimsRefused(bytes, ext, what, "cannot decode", err)) return false;
    // The module's decode allocates from the header: check the limit on the header first.
    const OiioApi* api = heavy(what, err);
    ImageProbe probe;
    if (!api || !api->probe(bytes, ext, what, &probe, err)) return false;
    if (uint64_t(probe.width) * uint64_t(probe.height) > max_pixels) {
      *err = namedMessage(what, codec::overPixelsLimit(probe.width, probe.height, max_pixels));
      return false;
    }
    return api->decode(bytes, ext, what, out, err);
  }
  std::string reason;
  const bool png = std::strcmp(ext, "png") == 0;
  const bool ok = png ? codec::pngDecode(bytes.data(), bytes.size(), max_pixels, out, &reason, keep)
                      : codec::jpegDecode(bytes.data(), bytes.size(), max_pixels, out, &reason);
  if (!ok) *err = namedMessage(what, std::string("cannot decode the ") + ext + " image (" + reason + ")");
  return ok;
}

namespace {
// The channels of an RGB(A) image outside `keep` dropped (keptChannels): in place, then the
// buffer shrunk. Grey images keep theirs.
void keepChannels(Image* img, ChannelRun keep) {
  const int ch = img->channels;
  const ChannelRun kept = keptChannels(ch, keep);
  if (img->first_channel != 0 || (kept.first == 0 && kept.count == ch)) return;
  const int first = kept.first, count = kept.count;
  const size_t n = size_t(img->width) * size_t(img->height);
  auto pick = [&](auto& px) {
    codec::pickChannels(px.data(), size_t(ch), size_t(first), size_t(count), n, px.data());
    px.resize(n * size_t(count));
    px.shrink_to_fit();
  };
  if (img->isFloat()) pick(img->pixelsf);
  else pick(img->pixels8);
  img->channels = count;
  img->first_channel = first;
}
}  // namespace

bool decodeImageReduced(const std::vector<uint8_t>& bytes, const std::string& what, int halvings, MipFilter filter,
                        Image* out, std::string* err, uint64_t max_pixels, ChannelRun keep) {
  Image img;
  int left = std::max(0, halvings);
  const char* ext = formatExtension(bytes);
  if (left > 0 && ext && std::strcmp(ext, "jpg") == 0) {
    std::string reason;
    int done = left;
    if (!codec::jpegDecode(bytes.data(), bytes.size(), max_pixels, &img, &reason, &done)) {
      *err = namedMessage(what, std::string("cannot decode the jpg image (") + reason + ")");
      return false;
    }
    left -= done;
  } else if (!decodeImage(bytes, what, &img, err, max_pixels, keep)) {
    return false;
  }
  keepChannels(&img, keep);
  for (; left > 0 && (img.width > 1 || img.height > 1); --left) img = halveImage(img, filter);
  *out = std::move(img);
  return true;
}

bool decodeImageWithOiio(const std::vector<uint8_t>& bytes, const std::string& what, Image* out, std::string* err) {
  const char* ext = formatExtension(bytes);
  const OiioApi* api = detail::moduleApi<OiioApi>(err);
  if (!ext || !api) return false;
  return api->decode(bytes, ext, what, out, err);
}

bool probeImage(const std::vector<uint8_t>& bytes, const std::string& what, ImageProbe* out, std::string* err) {
  const char* ext = formatExtension(bytes);
  if (!ext) {
    *err = namedMessage(what, "not a PNG, JPEG, WebP, HDR or EXR image");
    return false;
  }
  if (webp(ext)) return webpProbe(bytes, what, out, err);
  if (!light(ext)) {
    if (exrClaimsRefused(bytes, ext, what, "cannot read the header of", err)) return false;
    const OiioApi* api = heavy(what, err);
    return api && api->probe(bytes, ext, what, out, err);
  }
  // The decoder's own header reader: no pixel is decoded here.
  codec::Header h;
  std::string reason;
  const bool ok = std::strcmp(ext, "png") == 0 ? codec::pngHeader(bytes.data(), bytes.size(), &h, &reason)
                                               : codec::jpegHeader(bytes.data(), bytes.size(), &h, &reason);
  if (!ok) {
    *err = namedMessage(what, std::string("cannot read the header of the ") + ext + " image (" + reason + ")");
    return false;
  }
  out->width = h.width;
  out->height = h.height;
  out->channels = h.channels;
  out->is_float = false;
  out->idct_scaled = std::strcmp(ext, "png") != 0;
  return true;
}

bool readImageFile(const std::string& path, Image* out, std::string* err) {
  std::vector<uint8_t> bytes;
  if (!readWholeFile(path, &bytes, err)) return false;
  return decodeImage(bytes, path, out, err);
}

bool writeImage(const std::string& path, int width, int height, int channels, const uint8_t* pixels,
                std::string* err) {
  const std::string ext = lowerExtension(path);
  const bool png = ext == ".png" || ext.empty();
  if (!png && ext != ".jpg" && ext != ".jpeg") {
    const OiioApi* api = heavy(path, err);
    return api && api->write(path, width, height, channels, pixels, err);
  }
  // Exactly the path given (PNG where the extension says nothing).
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) {
    *err = path + ": cannot write the image (" + std::strerror(errno) + ")";
    return false;
  }
  std::string reason;
  bool ok = png ? codec::pngEncode(file, width, height, channels, pixels, kPngLevel, &reason)
                : codec::jpegEncode(file, width, height, channels, pixels, 95, &reason);
  // Buffered bytes reach the file only here: a full disk shows up at the flush or close.
  if (ok && std::fflush(file) != 0) {
    ok = false;
    reason = std::strerror(errno);
  }
  if (std::fclose(file) != 0 && ok) {
    ok = false;
    reason = std::strerror(errno);
  }
  if (!ok) *err = path + ": cannot write the image (" + reason + ")";
  return ok;
}

bool compareImageFiles(const std::string& a, const std::string& b, double fail_threshold,
                       const std::string& diff_path, CompareStats* stats, std::string* err) {
  const OiioApi* api = detail::moduleApi<OiioApi>(err);
  return api && api->compare(a, b, fail_threshold, diff_path, stats, err);
}

}  // namespace gp
