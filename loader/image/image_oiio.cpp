#include "image/image_oiio.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>

namespace gp {
namespace {

// The file's bytes for OpenImageIO's readers. Not OIIO::Filesystem::IOMemReader: its pread
// in 2.4 clamps a read with `size - offset` in unsigned arithmetic, so a read at an offset
// past the end (an EXR offset table pointing outside the file, a fuzz finding,
// docs/fuzzing.md) copied from beyond the buffer. Here every read is bounded by the bytes.
class BoundedReader final : public OIIO::Filesystem::IOProxy {
 public:
  BoundedReader(const uint8_t* data, size_t size) : IOProxy("", Read), data_(data), size_(size) {}
  const char* proxytype() const override { return "gltf-preview bounded reader"; }
  size_t read(void* buf, size_t n) override {
    const size_t got = pread(buf, n, m_pos);
    m_pos += int64_t(got);
    return got;
  }
  size_t pread(void* buf, size_t n, int64_t offset) override {
    if (!buf || offset < 0 || uint64_t(offset) >= size_) return 0;
    n = std::min(n, size_ - size_t(offset));
    std::memcpy(buf, data_ + offset, n);
    return n;
  }
  size_t write(const void*, size_t) override { return 0; }
  size_t pwrite(const void*, size_t, int64_t) override { return 0; }
  size_t size() const override { return size_; }

 private:
  const uint8_t* data_;
  size_t size_;
};

// Radiance HDR and EXR: decoded as float, and read through BoundedReader.
bool floatFormat(const char* ext) { return std::strcmp(ext, "hdr") == 0 || std::strcmp(ext, "exr") == 0; }

// The proxy for `ext`'s reader: the bounded one for the formats the product sends here
// (image.cpp: Radiance HDR and EXR). OpenImageIO's JPEG reader, which only tests reach (the
// cross-check of the project's own decoders), does not read through a proxy of another type,
// so the others keep IOMemReader.
std::unique_ptr<OIIO::Filesystem::IOProxy> readerFor(const char* ext, const std::vector<uint8_t>& bytes) {
  if (floatFormat(ext)) return std::make_unique<BoundedReader>(bytes.data(), bytes.size());
  return std::make_unique<OIIO::Filesystem::IOMemReader>(bytes.data(), bytes.size());
}

}  // namespace

bool oiioDecode(const std::vector<uint8_t>& bytes, const char* ext, const std::string& what, Image* out,
                std::string* err) {
  const std::unique_ptr<OIIO::Filesystem::IOProxy> proxy = readerFor(ext, bytes);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  const std::string name = std::string("image.") + ext;
  auto input = OIIO::ImageInput::create(ext, false, &config);
  OIIO::ImageSpec opened;
  if (!input || !input->set_ioproxy(proxy.get()) || !input->open(name, opened, config)) {
    *err = namedMessage(what, std::string("cannot decode the ") + ext + " image (" + OIIO::geterror() + ")");
    return false;
  }
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1 || spec.depth != 1) {
    *err = namedMessage(what, "the image has no pixels");
    return false;
  }
  // Into a local image, handed over only when the whole read succeeded: a file that breaks
  // half-way leaves `out` as it was (a fuzz finding, docs/fuzzing.md).
  Image img;
  const int channels = std::min(spec.nchannels, 4);
  img.width = spec.width;
  img.height = spec.height;
  img.channels = channels;
  const size_t count = size_t(spec.width) * size_t(spec.height) * size_t(channels);
  const bool hdr = floatFormat(ext);
  const OIIO::TypeDesc type = hdr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  bool ok = true;
  try {
    void* data;
    if (hdr) {
      img.pixelsf.assign(count, 0.0f);
      data = img.pixelsf.data();
    } else {
      img.pixels8.assign(count, 0);
      data = img.pixels8.data();
    }
    if (spec.tile_width > 0) {
      ok = input->read_image(0, 0, 0, channels, type, data);
    } else {
      // A scanline file row by row: read_image converts through a buffer of at least 256
      // rows whatever the height (OpenImageIO's read_chunk), so that a 60-byte Radiance HDR
      // claiming one row of 67 million pixels asked for 206 GB and ended the process with an
      // uncaught std::bad_alloc (a fuzz finding, docs/fuzzing.md). One row is the most
      // read_scanline holds besides the image itself.
      const size_t row = size_t(spec.width) * size_t(channels) * type.size();
      for (int y = 0; ok && y < spec.height; ++y)
        ok = input->read_scanline(spec.y + y, 0, type, static_cast<char*>(data) + size_t(y) * row);
    }
  } catch (const std::bad_alloc&) {
    *err = namedMessage(what, std::string("cannot decode the ") + ext + " image (out of memory)");
    return false;
  }
  if (!ok) {
    *err = namedMessage(what, std::string("cannot decode the ") + ext + " image (" + input->geterror() + ")");
    return false;
  }
  img.srgb = out->srgb;
  *out = std::move(img);
  return true;
}

bool oiioProbe(const std::vector<uint8_t>& bytes, const char* ext, const std::string& what, ImageProbe* out,
               std::string* err) {
  // open() reads the header only; no pixel is decoded here.
  const std::unique_ptr<OIIO::Filesystem::IOProxy> proxy = readerFor(ext, bytes);
  OIIO::ImageSpec config;
  auto input = OIIO::ImageInput::create(ext, false, &config);
  OIIO::ImageSpec opened;
  if (!input || !input->set_ioproxy(proxy.get()) || !input->open(std::string("image.") + ext, opened, config)) {
    *err = namedMessage(what, std::string("cannot read the header of the ") + ext + " image (" + OIIO::geterror() + ")");
    return false;
  }
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1 || spec.depth != 1) {
    *err = namedMessage(what, "the image has no pixels");
    return false;
  }
  out->width = spec.width;
  out->height = spec.height;
  out->channels = std::min(spec.nchannels, 4);
  out->is_float = floatFormat(ext);
  return true;
}

bool oiioWrite(const std::string& path, int width, int height, int channels,
               const uint8_t* pixels, std::string* err) {
  std::string name = path;
  if (OIIO::Filesystem::extension(path).empty()) name += ".png";
  auto output = OIIO::ImageOutput::create(name);
  if (!output) {
    *err = path + ": no image format for this file name (" + OIIO::geterror() + ")";
    return false;
  }
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!output->open(path, spec) ||
      !output->write_image(OIIO::TypeDesc::UINT8, pixels) || !output->close()) {
    *err = path + ": cannot write the image (" + output->geterror() + ")";
    return false;
  }
  return true;
}

bool oiioCompare(const std::string& a, const std::string& b, double fail_threshold,
                 const std::string& diff_path, CompareStats* stats, std::string* err) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  OIIO::ImageBuf ia(a, 0, 0, nullptr, &config), ib(b, 0, 0, nullptr, &config);
  if (!ia.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    *err = a + ": cannot read the image (" + ia.geterror() + ")";
    return false;
  }
  if (!ib.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    *err = b + ": cannot read the image (" + ib.geterror() + ")";
    return false;
  }
  if (ia.spec().width != ib.spec().width || ia.spec().height != ib.spec().height) {
    *err = a + ": size " + std::to_string(ia.spec().width) + "x" +
           std::to_string(ia.spec().height) + " differs from " + b + " (" +
           std::to_string(ib.spec().width) + "x" + std::to_string(ib.spec().height) + ")";
    return false;
  }
  // Alpha is not counted: compare the RGB channels only.
  OIIO::ROI roi = ia.roi();
  roi.chbegin = 0;
  roi.chend = std::min({3, ia.nchannels(), ib.nchannels()});
  auto r = OIIO::ImageBufAlgo::compare(ia, ib, fail_threshold, fail_threshold, roi);
  stats->width = ia.spec().width;
  stats->height = ia.spec().height;
  stats->max_error = r.maxerror;
  stats->failing_pixels = int64_t(r.nfail);
  stats->failing_percent = 100.0 * double(r.nfail) / double(int64_t(stats->width) * stats->height);
  stats->rms_error = r.rms_error;
  stats->psnr = r.PSNR;
  if (!diff_path.empty()) {
    // |a - b| scaled by 10 so that small differences are visible; alpha 1.
    OIIO::ImageBuf ra = OIIO::ImageBufAlgo::channels(ia, 3, {0, 1, 2});
    OIIO::ImageBuf rb = OIIO::ImageBufAlgo::channels(ib, 3, {0, 1, 2});
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(ra, rb);
    diff = OIIO::ImageBufAlgo::mul(diff, 10.0f);
    diff = OIIO::ImageBufAlgo::clamp(diff, 0.0f, 1.0f);
    if (!diff.write(diff_path, OIIO::TypeDesc::UINT8)) {
      *err = diff_path + ": cannot write the difference image (" + diff.geterror() + ")";
      return false;
    }
  }
  return true;
}

}  // namespace gp

extern "C" __attribute__((visibility("default"))) const gp::OiioApi* gp_oiio_api() {
  // No thread pool: a thumbnail compares or writes one small image, and pool threads left
  // running at exit crash LeakSanitizer's tracer in the sanitizer build. OpenEXR gets no
  // pool either (exr_threads -1: it decodes in the calling thread): it allocates two line
  // buffers per pool thread from the header, one without a pool (the loader decodes several
  // images at once anyway).
  static const bool one_thread = OIIO::attribute("threads", 1);
  static const bool no_exr_pool = OIIO::attribute("exr_threads", -1);
  (void)one_thread, (void)no_exr_pool;
  static const gp::OiioApi api = {gp::OiioApi::module.version, gp::oiioDecode, gp::oiioProbe, gp::oiioWrite,
                                  gp::oiioCompare};
  return &api;
}
