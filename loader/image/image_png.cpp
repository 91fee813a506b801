// PNG through libpng; the rows of a written PNG are compressed by libdeflate (one call over
// the whole image, faster than zlib and smaller at its level 1: docs/performance.md).
// libpng reports errors by longjmp: each setjmp below lives in a function whose own locals
// are trivial, and every object that owns memory (the libpng structs, the pixel and row
// buffers) lives in the caller, so a longjmp leaks nothing and the caller clears a
// half-filled image.
#include <libdeflate.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "image/image_codecs.h"

namespace gp::codec {
namespace {

constexpr size_t kChunkCap = size_t(8) << 20;

struct Job {
  const uint8_t* data = nullptr;
  size_t size = 0, pos = 0;
  char message[200] = {};
  uint64_t max_pixels = 0;
  bool header_only = false;
  bool over_limit = false;
  // Every allocation libpng makes goes through allocate(): none may exceed the cap, which is
  // libpng's chunk limit until the header is known and then what rows of that width need.
  size_t allocation_cap = kChunkCap;
  size_t refused = 0;  // the first request over the cap, for the reason
  Header header;
  ChannelRun keep;  // the channels wanted of the converted rows (keptChannels), all by default
  int first_channel = 0;  // of the converted rows, the first one in `pixels`
  std::vector<uint8_t>* pixels = nullptr;
  std::vector<uint8_t>* line = nullptr;  // one converted row, where only some channels are kept
  std::vector<png_bytep>* rows = nullptr;
};

void onError(png_structp png, png_const_charp msg) {
  auto* job = static_cast<Job*>(png_get_error_ptr(png));
  std::snprintf(job->message, sizeof job->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

png_voidp allocate(png_structp png, png_alloc_size_t n) {
  auto* job = static_cast<Job*>(png_get_mem_ptr(png));
  if (n > job->allocation_cap) {
    if (job->refused == 0) job->refused = n;
    return nullptr;  // libpng reports its own "out of memory", replaced by the reason below
  }
  return std::malloc(n);
}
void release(png_structp, png_voidp p) { std::free(p); }

void onRead(png_structp png, png_bytep out, png_size_t n) {
  auto* job = static_cast<Job*>(png_get_io_ptr(png));
  if (n > job->size - job->pos) png_error(png, "the data ends early");
  std::memcpy(out, job->data + job->pos, n);
  job->pos += n;
}

// A probe of a file that ends (or breaks) after a valid IHDR still reports the header, so
// that the limits are checked on the size it claims; the decode then fails on the rest.
bool headerFromIhdr(png_structp png, png_infop info, Job* job) {
  if (png_get_image_width(png, info) == 0) return false;  // no IHDR read
  static const int kChannels[7] = {1, 0, 3, 3, 2, 0, 4};  // by colour type 0..6
  const int color = png_get_color_type(png, info);
  if (color < 0 || color > 6 || kChannels[color] == 0) return false;
  int channels = kChannels[color];
  if ((channels == 1 || channels == 3) && png_get_valid(png, info, PNG_INFO_tRNS)) ++channels;
  job->header = {int(png_get_image_width(png, info)), int(png_get_image_height(png, info)), channels};
  return job->header.width > 0 && job->header.height > 0;
}

// The conversions stb_image made, so that decoded bytes do not change: palette to RGB,
// grey below 8 bits to 8, tRNS to an alpha channel, 16 bits to their high byte.
bool run(png_structp png, png_infop info, Job* job) {
  if (setjmp(png_jmpbuf(png))) return job->header_only && headerFromIhdr(png, info, job);
  png_set_read_fn(png, job, onRead);
  // zlib's Adler-32 of the inflated rows is not computed: each IDAT chunk's CRC-32, which
  // libpng checks (a mismatch in a critical chunk is an error), already covers every
  // compressed byte, and the sum cost as much as the inflate itself (docs/performance.md).
  png_set_option(png, PNG_IGNORE_ADLER32, PNG_OPTION_ON);
  // libpng's own caps (the header's size, the memory one ancillary chunk may take).
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  png_set_chunk_malloc_max(png, kChunkCap);
  // Every chunk but IHDR, PLTE, tRNS, IDAT and IEND is skipped unread (libpng's CRC loop
  // over a stack buffer): the pixels need none of them, and libpng 1.6's handlers for the
  // text and profile chunks allocate the length a chunk claims before they read it, so a
  // 200-byte file whose zTXt claims 2 GB got a 2 GB allocation.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_read_info(png, info);
  // The size and channels from IHDR, before libpng sizes its row buffers: the probe ends
  // here, and the decode checks the pixels limit before any buffer exists.
  if (!headerFromIhdr(png, info, job)) {
    std::snprintf(job->message, sizeof job->message, "the header has no pixels");
    return false;
  }
  if (job->header_only) return true;
  const uint64_t w = uint64_t(job->header.width), h = uint64_t(job->header.height);
  if (w * h > job->max_pixels) {
    job->over_limit = true;
    return false;
  }
  // A row of 16-bit RGBA, libpng's row and previous-row buffers, and its own small state.
  job->allocation_cap = std::max(kChunkCap, size_t(16) * size_t(w) + (size_t(64) << 10));
  const Header claimed = job->header;
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (depth == 16) png_set_strip_16(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (int(png_get_image_width(png, info)) != claimed.width || int(png_get_image_height(png, info)) != claimed.height ||
      int(png_get_channels(png, info)) != claimed.channels) {
    std::snprintf(job->message, sizeof job->message, "the conversions changed the header's size or channels");
    return false;
  }
  const size_t row = size_t(w) * size_t(job->header.channels);
  if (png_get_rowbytes(png, info) != row) {
    std::snprintf(job->message, sizeof job->message, "unexpected row size after conversion");
    return false;
  }
  const ChannelRun kept = keptChannels(job->header.channels, job->keep);
  if (kept.count < job->header.channels && png_get_interlace_type(png, info) == PNG_INTERLACE_NONE) {
    // Row by row into one row buffer, the kept channels copied out of it: the whole image
    // at its full channel count never exists, and no second pass narrows it.
    const size_t ch = size_t(job->header.channels), count = size_t(kept.count), first = size_t(kept.first);
    job->pixels->resize(size_t(w) * count * size_t(h));
    job->line->resize(row);
    for (size_t y = 0; y < size_t(h); ++y) {
      png_read_row(png, job->line->data(), nullptr);
      pickChannels(job->line->data(), ch, first, count, size_t(w), job->pixels->data() + y * size_t(w) * count);
    }
    job->header.channels = kept.count;
    job->first_channel = kept.first;
  } else {
    job->pixels->assign(row * size_t(h), 0);
    job->rows->resize(size_t(h));
    for (size_t y = 0; y < size_t(h); ++y) (*job->rows)[y] = job->pixels->data() + y * row;
    png_read_image(png, job->rows->data());
  }
  // To IEND: the last IDAT's CRC and the end of the file are checked too.
  png_read_end(png, nullptr);
  return true;
}

bool readPng(const uint8_t* data, size_t size, Job* job, std::string* reason) {
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0) {
    *reason = "not a PNG signature";
    return false;
  }
  png_structp png =
      png_create_read_struct_2(PNG_LIBPNG_VER_STRING, job, onError, onWarning, job, allocate, release);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(png ? &png : nullptr, nullptr, nullptr);
    *reason = "libpng could not start";
    return false;
  }
  job->data = data;
  job->size = size;
  bool ok = false;
  try {
    ok = run(png, info, job);
  } catch (...) {  // std::bad_alloc from the buffers: not from inside libpng
    std::snprintf(job->message, sizeof job->message, "out of memory");
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) *reason = job->message;
  if (!ok && job->refused != 0)
    *reason = "libpng asked for " + std::to_string(job->refused) + " bytes at once, over the decoder's cap of " +
              std::to_string(job->allocation_cap) + " for this image";
  return ok;
}

struct WriteJob {
  std::FILE* file = nullptr;
  char message[200] = {};
};

// fwrite, with the system's reason (a full disk) when it writes short.
void onWrite(png_structp png, png_bytep data, png_size_t n) {
  auto* job = static_cast<WriteJob*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, n, job->file) != n) png_error(png, std::strerror(errno));
}
void onFlush(png_structp) {}

void onWriteError(png_structp png, png_const_charp msg) {
  auto* job = static_cast<WriteJob*>(png_get_error_ptr(png));
  std::snprintf(job->message, sizeof job->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}

// The Paeth predictor of the PNG specification (9.4), with its distances written without p.
inline uint8_t paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  return uint8_t(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

// Every row Paeth-filtered (filter byte 4 first): what libpng's png_write_row made with
// PNG_FILTER_PAETH, into one buffer for the one-shot compressor.
std::vector<uint8_t> paethRows(int width, int height, int channels, const uint8_t* pixels) {
  const size_t row = size_t(width) * size_t(channels), bpp = size_t(channels);
  std::vector<uint8_t> out((row + 1) * size_t(height));
  for (size_t y = 0; y < size_t(height); ++y) {
    uint8_t* o = out.data() + y * (row + 1);
    const uint8_t* cur = pixels + y * row;
    *o++ = 4;
    if (y == 0) {  // no row above: Paeth predicts the left neighbour
      for (size_t i = 0; i < bpp; ++i) o[i] = cur[i];
      for (size_t i = bpp; i < row; ++i) o[i] = uint8_t(cur[i] - cur[i - bpp]);
      continue;
    }
    const uint8_t* up = cur - row;
    for (size_t i = 0; i < bpp; ++i) o[i] = uint8_t(cur[i] - up[i]);
    for (size_t i = bpp; i < row; ++i) o[i] = uint8_t(cur[i] - paeth(cur[i - bpp], up[i], up[i - bpp]));
  }
  return out;
}

// The header through libpng (signature, IHDR), the compressed rows as IDAT chunks of at
// most 1 MiB, then IEND.
bool runWrite(png_structp png, png_infop info, WriteJob* job, int width, int height, int channels,
              const uint8_t* zdata, size_t zsize) {
  if (setjmp(png_jmpbuf(png))) return false;
  static const int kTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                               PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_write_fn(png, job, onWrite, onFlush);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, kTypes[channels - 1],
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  constexpr size_t kIdat = size_t(1) << 20;
  static const png_byte kIdatName[] = "IDAT", kIendName[] = "IEND";
  for (size_t at = 0; at < zsize; at += kIdat) png_write_chunk(png, kIdatName, zdata + at, std::min(kIdat, zsize - at));
  png_write_chunk(png, kIendName, nullptr, 0);
  return true;
}

}  // namespace

bool pngHeader(const uint8_t* data, size_t size, Header* out, std::string* reason) {
  Job job;
  job.header_only = true;
  if (!readPng(data, size, &job, reason)) return false;
  *out = job.header;
  return true;
}

bool pngDecode(const uint8_t* data, size_t size, uint64_t max_pixels, Image* out, std::string* reason,
               ChannelRun keep) {
  std::vector<uint8_t> pixels, line;
  std::vector<png_bytep> rows;
  Job job;
  job.max_pixels = max_pixels;
  job.keep = keep;
  job.pixels = &pixels;
  job.line = &line;
  job.rows = &rows;
  const bool ok = readPng(data, size, &job, reason);
  if (job.over_limit) *reason = overPixelsLimit(job.header.width, job.header.height, max_pixels);
  if (!ok) return false;
  out->width = job.header.width;
  out->height = job.header.height;
  out->channels = job.header.channels;
  out->first_channel = job.first_channel;
  out->pixelsf.clear();
  out->pixels8 = std::move(pixels);
  return true;
}

bool pngEncode(std::FILE* file, int width, int height, int channels, const uint8_t* pixels, int level,
               std::string* reason) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4) {
    *reason = "nothing to write";
    return false;
  }
  std::vector<uint8_t> filtered, z;
  try {
    filtered = paethRows(width, height, channels, pixels);
    const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> c(
        libdeflate_alloc_compressor(level), libdeflate_free_compressor);
    if (!c) {
      *reason = "libdeflate could not start";
      return false;
    }
    z.resize(libdeflate_zlib_compress_bound(c.get(), filtered.size()));
    z.resize(libdeflate_zlib_compress(c.get(), filtered.data(), filtered.size(), z.data(), z.size()));
  } catch (const std::bad_alloc&) {
    *reason = "out of memory";
    return false;
  }
  if (z.empty()) {  // the bound is never too small: a failure here is libdeflate's own
    *reason = "libdeflate could not compress the rows";
    return false;
  }
  filtered = {};
  WriteJob job;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &job, onWriteError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(png ? &png : nullptr, nullptr);
    *reason = "libpng could not start";
    return false;
  }
  job.file = file;
  const bool ok = runWrite(png, info, &job, width, height, channels, z.data(), z.size());
  png_destroy_write_struct(&png, &info);
  if (!ok) *reason = job.message;
  return ok;
}

std::string overPixelsLimit(int width, int height, uint64_t max_pixels) {
  return "image is " + std::to_string(width) + "x" + std::to_string(height) + " pixels, over the pixels limit of " +
         std::to_string(max_pixels) + " (raise it with --limit pixels=N)";
}

}  // namespace gp::codec
