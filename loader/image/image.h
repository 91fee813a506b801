// The project's image module: the only code that includes image-library headers. PNG goes
// through libpng and JPEG through libjpeg-turbo (a light path, both maintained for hostile
// input); Radiance HDR, EXR, other formats and image comparison through OpenImageIO, loaded
// on first use. Straight (unassociated) alpha on read and write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "image/mipmaps.h"
#include "scene.h"

namespace gp {

// The one form of the image functions' messages: "what: reason", or the reason alone when
// `what` is empty (for a caller that names the source itself, as the loader does with the
// glTF path of the image).
inline std::string namedMessage(const std::string& what, const std::string& reason) {
  return what.empty() ? reason : what + ": " + reason;
}

// Each image's pixel cap unless a caller passes its own (LoadLimits::pixels, --limit pixels=N).
constexpr uint64_t kDefaultMaxImagePixels = uint64_t(8192) * 8192;

// Decodes encoded bytes (PNG, JPEG; HDR and EXR as linear float) into `out`,
// top row first. `what` names the source in messages (namedMessage). The header's size is checked
// against `max_pixels` before any pixel buffer is allocated. False + `err` on failure,
// with `out` untouched. `keep`: a PNG decode keeps only that run of an RGB(A) image's
// channels (keptChannels, Image::first_channel), dropping the rest row by row; other
// formats decode every channel.
bool decodeImage(const std::vector<uint8_t>& bytes, const std::string& what, Image* out,
                 std::string* err, uint64_t max_pixels = kDefaultMaxImagePixels, ChannelRun keep = {});

// decodeImage, then halved `halvings` times (loader/image/mipmaps.h, by `filter`): a JPEG is
// decoded at 1/2, 1/4 or 1/8 of its size by libjpeg-turbo for up to three of them (its
// IDCT's own scaling, in the encoded values), then halved for the rest; other formats are
// decoded whole, then halved. The limits apply to the full size.
// `keep`: the channels a caller reads of an RGB(A) image (keptChannels, Image::first_channel);
// the others are dropped, by the PNG decoder row by row as it decodes, else after the decode
// (before any halving).
bool decodeImageReduced(const std::vector<uint8_t>& bytes, const std::string& what, int halvings, MipFilter filter,
                        Image* out, std::string* err, uint64_t max_pixels = kDefaultMaxImagePixels,
                        ChannelRun keep = {});

// The same decode through OpenImageIO, whatever the format (for tests of the two paths).
bool decodeImageWithOiio(const std::vector<uint8_t>& bytes, const std::string& what, Image* out,
                         std::string* err);

struct ImageProbe {
  int width = 0, height = 0, channels = 0;
  bool is_float = false;  // HDR or EXR: decodes to linear float
  // JPEG: a reduced decode scales in the IDCT (1/2, 1/4, 1/8, sides rounded up); any other
  // format is decoded whole, then halved (sides rounded down).
  bool idct_scaled = false;
};

// Reads only the header of encoded bytes (PNG, JPEG, HDR, EXR): size, channels and
// whether it decodes to float, so that limits are checked before any decode.
// False + `err` (namedMessage: `what`, then the reason) when the format is unknown or the
// header is bad.
bool probeImage(const std::vector<uint8_t>& bytes, const std::string& what, ImageProbe* out,
                std::string* err);

// Reads and decodes an image file. False + `err` (naming the file) on failure.
bool readImageFile(const std::string& path, Image* out, std::string* err);

// Writes 8-bit pixels (top row first, `channels` interleaved) to exactly `path`; the
// format follows the extension (PNG when there is none). False + `err` (naming the
// path and the reason: a full disk, a missing folder) on failure.
bool writeImage(const std::string& path, int width, int height, int channels,
                const uint8_t* pixels, std::string* err);

struct CompareStats {
  int width = 0, height = 0;
  double max_error = 0.0;  // largest RGB channel difference, in [0, 1]
  int64_t failing_pixels = 0;  // pixels with some RGB channel over the threshold
  double failing_percent = 0.0;
  double rms_error = 0.0;
  double psnr = 0.0;
};

// Compares the RGB channels of two image files of the same size with
// OpenImageIO's comparison: a pixel fails where a channel differs by more than
// `fail_threshold`. Writes an amplified difference image to `diff_path` when it
// is not empty. False + `err` when a file cannot be read or the sizes differ.
bool compareImageFiles(const std::string& a, const std::string& b, double fail_threshold,
                       const std::string& diff_path, CompareStats* stats, std::string* err);

}  // namespace gp
