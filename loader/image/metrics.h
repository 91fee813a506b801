// Image error metrics on decoded 8-bit pixels: RMSE, PSNR, maximum channel error, share of
// pixels over a threshold, and SSIM, optionally restricted to a mask. CPU only; no image
// library is involved (the pixels come from image.h or from a renderer).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene.h"

namespace gp {

struct Metrics {
  int width = 0, height = 0;
  int64_t counted_pixels = 0;  // pixels inside the mask
  double rmse = 0.0;  // over the RGB channels, values in [0, 1]
  double psnr = 0.0;  // 20 log10(1 / rmse) in dB; +inf for identical images
  double max_error = 0.0;  // largest RGB channel difference, in [0, 1]
  int64_t over_pixels = 0;  // pixels with some RGB channel over the threshold
  double over_percent = 0.0;  // over_pixels / counted_pixels * 100
  double ssim = 1.0;  // mean SSIM of luminance (Wang et al. 2004), Gaussian 11x11
};

enum class MaskKind { None,
                      Sphere,
                      Background,
                      Band };

struct MaskSpec {
  MaskKind kind = MaskKind::None;
  int band = 0;  // Band: pixels within this many pixels (Chebyshev) of the silhouette are left out
};

// Parses "sphere", "background" or "band:N" (N >= 0). False when the text is none of these.
bool parseMaskSpec(const std::string& text, MaskSpec* out);

// Per-pixel coverage in [0, 255] from the alpha of an RGBA image (a `--background none`
// render: alpha 0 = background, 255 = fully covered). Empty when the image has no alpha.
std::vector<uint8_t> coverageFromAlpha(const Image& image);

// A mask (1 = counted) of width x height pixels from a coverage image: Sphere = coverage
// >= 128, Background = coverage < 128, Band = every pixel farther than `band` pixels
// (Chebyshev distance) from a silhouette pixel, a silhouette pixel being partly covered or
// on the other side of 128 from a 4-neighbour. Kind None gives an empty mask (all counted).
std::vector<uint8_t> makeMask(const std::vector<uint8_t>& coverage, int width, int height,
                              const MaskSpec& spec);

// Compares the RGB channels of two 8-bit images of one size (3 or 4 channels each; alpha is
// not counted). A pixel is over the threshold when a channel differs by more than
// `fail_threshold` (in [0, 1]). `mask` is empty (all pixels) or width * height bytes, nonzero
// = counted. SSIM averages the SSIM map over window centres inside the mask. False + `err`
// when the sizes differ, an image is not 8-bit, the mask has the wrong size or is empty.
bool computeMetrics(const Image& a, const Image& b, const std::vector<uint8_t>& mask,
                    double fail_threshold, Metrics* out, std::string* err);

// Mean SSIM of two single-channel images in [0, 1] (width * height values each) with the
// Gaussian 11x11 window (sigma 1.5), C1 = (0.01)^2, C2 = (0.03)^2, windows that fit inside
// the image (the whole image as one window when it is smaller than 11 pixels), averaged over
// window centres where `mask` (empty = all) is nonzero. Returns 1 when no centre is counted.
double ssim(const std::vector<double>& a, const std::vector<double>& b, int width, int height,
            const std::vector<uint8_t>& mask);

// Median, minimum and maximum of a set of timings (benchmarks and the window's --timings).
struct TimingSummary {
  double median = 0.0, min = 0.0, max = 0.0;
  size_t count = 0;
};
TimingSummary summarizeTimings(std::vector<double> samples);

}  // namespace gp
