#include "image/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gp {

bool parseMaskSpec(const std::string& text, MaskSpec* out) {
  if (text == "sphere") {
    *out = {MaskKind::Sphere, 0};
    return true;
  }
  if (text == "background") {
    *out = {MaskKind::Background, 0};
    return true;
  }
  if (text.rfind("band:", 0) == 0 && text.size() > 5) {
    int n = 0;
    for (size_t i = 5; i < text.size(); ++i) {
      if (text[i] < '0' || text[i] > '9' || n > 100000) return false;
      n = n * 10 + (text[i] - '0');
    }
    *out = {MaskKind::Band, n};
    return true;
  }
  return false;
}

std::vector<uint8_t> coverageFromAlpha(const Image& image) {
  if (image.channels != 4 || image.pixels8.empty()) return {};
  const size_t n = size_t(image.width) * size_t(image.height);
  std::vector<uint8_t> c(n);
  for (size_t i = 0; i < n; ++i) c[i] = image.pixels8[i * 4 + 3];
  return c;
}

std::vector<uint8_t> makeMask(const std::vector<uint8_t>& coverage, int w, int h, const MaskSpec& spec) {
  if (spec.kind == MaskKind::None) return {};
  const size_t n = size_t(w) * size_t(h);
  std::vector<uint8_t> mask(n, 0);
  if (coverage.size() != n) return mask;
  auto inside = [&](int x, int y) { return coverage[size_t(y) * size_t(w) + size_t(x)] >= 128; };
  if (spec.kind == MaskKind::Sphere || spec.kind == MaskKind::Background) {
    const bool want = spec.kind == MaskKind::Sphere;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) mask[size_t(y) * size_t(w) + size_t(x)] = inside(x, y) == want;
    return mask;
  }
  // Silhouette pixels, then a separable max filter of radius `band` (a square, i.e. the
  // Chebyshev distance), so the cost grows with the band only linearly.
  std::vector<uint8_t> edge(n, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t c = coverage[size_t(y) * size_t(w) + size_t(x)];
      bool e = c > 0 && c < 255;
      const bool in = inside(x, y);
      if (x > 0 && inside(x - 1, y) != in) e = true;
      if (x + 1 < w && inside(x + 1, y) != in) e = true;
      if (y > 0 && inside(x, y - 1) != in) e = true;
      if (y + 1 < h && inside(x, y + 1) != in) e = true;
      edge[size_t(y) * size_t(w) + size_t(x)] = e;
    }
  const int r = spec.band;
  std::vector<uint8_t> horiz(n, 0);
  for (int y = 0; y < h; ++y) {
    int last = std::numeric_limits<int>::min() / 2;  // last edge column seen from the left
    std::vector<int> next(size_t(w) + 1, std::numeric_limits<int>::max() / 2);
    for (int x = w - 1; x >= 0; --x)
      next[size_t(x)] = edge[size_t(y) * size_t(w) + size_t(x)] ? x : next[size_t(x) + 1];
    for (int x = 0; x < w; ++x) {
      if (edge[size_t(y) * size_t(w) + size_t(x)]) last = x;
      horiz[size_t(y) * size_t(w) + size_t(x)] = (x - last <= r) || (next[size_t(x)] - x <= r);
    }
  }
  for (int x = 0; x < w; ++x) {
    int last = std::numeric_limits<int>::min() / 2;
    std::vector<int> next(size_t(h) + 1, std::numeric_limits<int>::max() / 2);
    for (int y = h - 1; y >= 0; --y)
      next[size_t(y)] = horiz[size_t(y) * size_t(w) + size_t(x)] ? y : next[size_t(y) + 1];
    for (int y = 0; y < h; ++y) {
      if (horiz[size_t(y) * size_t(w) + size_t(x)]) last = y;
      const bool near = (y - last <= r) || (next[size_t(y)] - y <= r);
      mask[size_t(y) * size_t(w) + size_t(x)] = !near;
    }
  }
  return mask;
}

double ssim(const std::vector<double>& a, const std::vector<double>& b, int w, int h,
            const std::vector<uint8_t>& mask) {
  constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;
  auto index = [&](int x, int y) { return size_t(y) * size_t(w) + size_t(x); };
  auto ssimOf = [&](double mx, double my, double vx, double vy, double cxy) {
    return ((2.0 * mx * my + kC1) * (2.0 * cxy + kC2)) / ((mx * mx + my * my + kC1) * (vx + vy + kC2));
  };
  if (w < 11 || h < 11) {
    // Too small for the window: one window over the counted pixels.
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, n = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!mask.empty() && !mask[i]) continue;
      sx += a[i], sy += b[i], sxx += a[i] * a[i], syy += b[i] * b[i], sxy += a[i] * b[i], n += 1;
    }
    if (n == 0) return 1.0;
    const double mx = sx / n, my = sy / n;
    return ssimOf(mx, my, sxx / n - mx * mx, syy / n - my * my, sxy / n - mx * my);
  }
  constexpr int kR = 5;
  double g[2 * kR + 1], gs = 0.0;
  for (int i = -kR; i <= kR; ++i) gs += g[i + kR] = std::exp(-double(i * i) / (2.0 * 1.5 * 1.5));
  for (double& v : g) v /= gs;
  // Separable Gaussian of the five moments; the vertical pass keeps only full windows.
  const int vw = w - 2 * kR;
  std::vector<double> hx[5];
  for (auto& v : hx) v.assign(size_t(vw) * size_t(h), 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < vw; ++x) {
      double m[5] = {0, 0, 0, 0, 0};
      for (int k = 0; k <= 2 * kR; ++k) {
        const double va = a[index(x + k, y)], vb = b[index(x + k, y)], gk = g[k];
        m[0] += gk * va, m[1] += gk * vb, m[2] += gk * va * va, m[3] += gk * vb * vb, m[4] += gk * va * vb;
      }
      for (int c = 0; c < 5; ++c) hx[c][size_t(y) * size_t(vw) + size_t(x)] = m[c];
    }
  double sum = 0.0;
  int64_t count = 0;
  for (int y = kR; y < h - kR; ++y)
    for (int x = 0; x < vw; ++x) {
      if (!mask.empty() && !mask[index(x + kR, y)]) continue;
      double m[5] = {0, 0, 0, 0, 0};
      for (int k = -kR; k <= kR; ++k)
        for (int c = 0; c < 5; ++c) m[c] += g[k + kR] * hx[c][size_t(y + k) * size_t(vw) + size_t(x)];
      sum += ssimOf(m[0], m[1], m[2] - m[0] * m[0], m[3] - m[1] * m[1], m[4] - m[0] * m[1]);
      ++count;
    }
  return count ? sum / double(count) : 1.0;
}

bool computeMetrics(const Image& a, const Image& b, const std::vector<uint8_t>& mask,
                    double fail_threshold, Metrics* out, std::string* err) {
  if (a.width != b.width || a.height != b.height) {
    *err = "size " + std::to_string(a.width) + "x" + std::to_string(a.height) + " differs from " +
           std::to_string(b.width) + "x" + std::to_string(b.height);
    return false;
  }
  if (a.pixels8.empty() || b.pixels8.empty() || a.channels < 3 || b.channels < 3) {
    *err = "the metrics need 8-bit RGB or RGBA images";
    return false;
  }
  const size_t n = size_t(a.width) * size_t(a.height);
  if (!mask.empty() && mask.size() != n) {
    *err = "the mask size differs from the image size";
    return false;
  }
  Metrics m;
  m.width = a.width;
  m.height = a.height;
  double sq = 0.0;
  std::vector<double> la(n), lb(n);
  // Threshold compared in 8-bit levels so that, e.g., 5.5/255 passes an exact step of 5.
  const double level_threshold = fail_threshold * 255.0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* pa = &a.pixels8[i * size_t(a.channels)];
    const uint8_t* pb = &b.pixels8[i * size_t(b.channels)];
    // SSIM on the luminance of the encoded values, as an image viewer shows them.
    la[i] = (0.2126 * pa[0] + 0.7152 * pa[1] + 0.0722 * pa[2]) / 255.0;
    lb[i] = (0.2126 * pb[0] + 0.7152 * pb[1] + 0.0722 * pb[2]) / 255.0;
    if (!mask.empty() && !mask[i]) continue;
    ++m.counted_pixels;
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(pa[c]) - int(pb[c]));
      worst = std::max(worst, d);
      sq += double(d) * double(d);
    }
    m.max_error = std::max(m.max_error, worst / 255.0);
    if (worst > level_threshold) ++m.over_pixels;
  }
  if (m.counted_pixels == 0) {
    *err = "the mask leaves no pixel to compare";
    return false;
  }
  m.rmse = std::sqrt(sq / (3.0 * double(m.counted_pixels))) / 255.0;
  m.psnr = m.rmse > 0.0 ? 20.0 * std::log10(1.0 / m.rmse) : std::numeric_limits<double>::infinity();
  m.over_percent = 100.0 * double(m.over_pixels) / double(m.counted_pixels);
  m.ssim = ssim(la, lb, a.width, a.height, mask);
  *out = m;
  return true;
}

TimingSummary summarizeTimings(std::vector<double> v) {
  TimingSummary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.count = v.size();
  s.min = v.front();
  s.max = v.back();
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  return s;
}

}  // namespace gp
