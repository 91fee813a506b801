// gp_pbr_sweep: the error of the GL path's --shading pbr (split sum, prefiltered cube, SH9
// irradiance) against its ground truth, the CPU reference's integral of the BRDF
// (--renderer cpu --shading pbr), on the ten spheres of samples/pbr, and the cost of the
// prefilter's knobs (PrefilterOptions: samples, face_size, levels) against that error.
// A benchmark, not a test: it prints and writes numbers, never asserts. See
// docs/error-vs-time.md ("The ground truth of --shading pbr") and bench/pbr_sweep.sh.
//
//   gp_pbr_sweep OUT_DIR [--source DIR]
//
// Writes OUT_DIR/pbr-spheres.md (per sphere, default knobs), pbr-knobs.csv and .md (one knob
// varied at a time around the defaults 128 / 6 / 64), pbr-knobs-{samples,face,levels}.dat
// (gnuplot), pbr-sh9.md (the irradiance alone), pbr-truth.png (GL above truth per sphere).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "environment/panorama.h"
#include "environment/prefilter.h"
#include "environment/sh9.h"
#include "image/image.h"
#include "image/metrics.h"
#include "loader.h"
#include "plan/environment_prep.h"
#include "platform/headless_context.h"
#include "reference/cpu_renderer.h"
#include "render/offscreen.h"
#include "render/renderer.h"

namespace fs = std::filesystem;
using namespace gp;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr int kSize = 160;  // pixels
constexpr int kTruthSsaa = 3;  // rays per pixel: 3 x 3
constexpr int kTruthSpp = 256;  // environment samples per ray
constexpr int kRounds = 3;  // prefilter timings per configuration

struct Errors {
  double mean = 0.0, max = 0.0, p99 = 0.0;  // 8-bit sRGB levels, per channel mean; per pixel largest channel
  double mean_grazing = 0.0, max_grazing = 0.0, mean_facing = 0.0, max_facing = 0.0;
  double linear_mean = 0.0;  // the same mean in linear light (decoded 8-bit values)
  int pixels = 0, grazing = 0;
};

double decode(double e) {
  e /= 255.0;
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

// Over the sphere pixels whose 3 x 3 neighbourhood the truth's rays all hit (the silhouette
// left out); n.v of the pixel centre's ray on the fitted sphere splits grazing from facing.
Errors compare(const std::vector<uint8_t>& gl, const ReferenceImage& ref, const SphereFit& fit,
               const CameraPose& pose) {
  const int w = ref.width, h = ref.height;
  const CameraMatrices cam = cameraMatrices(pose, w, h, true);
  std::vector<double> worst;
  Errors e;
  double sum = 0.0, sum_g = 0.0, sum_f = 0.0, sum_lin = 0.0;
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      bool inside = true;
      for (int j = -1; j <= 1 && inside; ++j)
        for (int i = -1; i <= 1 && inside; ++i) inside = ref.coverage[size_t((y + j) * w + x + i)] == 255;
      if (!inside) continue;
      const glm::dvec4 clip(2.0 * (x + 0.5) / w - 1.0, 1.0 - 2.0 * (y + 0.5) / h, 0.5, 1.0);
      const glm::dvec4 t = cam.mtex * clip;
      const glm::dvec3 d = glm::normalize(t.w < 0.0 ? -glm::dvec3(t) : glm::dvec3(t));
      const glm::dvec3 oc = cam.eye - fit.center;
      const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - fit.radius * fit.radius);
      if (disc < 0.0) continue;
      const glm::dvec3 n = glm::normalize(cam.eye + (-b - std::sqrt(disc)) * d - fit.center);
      const bool grazing = glm::dot(n, -d) < 0.3;
      double px = 0.0, mx = 0.0;
      for (int c = 0; c < 3; ++c) {
        const size_t k = size_t(y * w + x) * 4 + size_t(c);
        const double err = std::abs(double(gl[k]) - double(ref.rgba[k]));
        px += err / 3.0;
        mx = std::max(mx, err);
        sum_lin += std::abs(decode(gl[k]) - decode(ref.rgba[k])) / 3.0;
      }
      sum += px;
      if (grazing) {
        sum_g += px;
        e.max_grazing = std::max(e.max_grazing, mx);
        ++e.grazing;
      } else {
        sum_f += px;
        e.max_facing = std::max(e.max_facing, mx);
      }
      e.max = std::max(e.max, mx);
      ++e.pixels;
      worst.push_back(mx);
    }
  if (e.pixels == 0) return e;
  std::sort(worst.begin(), worst.end());
  e.mean = sum / e.pixels;
  e.linear_mean = sum_lin / e.pixels;
  e.p99 = worst[size_t(0.99 * double(worst.size() - 1))];
  e.mean_grazing = e.grazing ? sum_g / e.grazing : 0.0;
  e.mean_facing = e.pixels > e.grazing ? sum_f / (e.pixels - e.grazing) : 0.0;
  return e;
}

struct Sphere {
  std::string name;
  double metallic = 0.0, roughness = 0.0;
  Scene scene;
  SphereFit fit;
  CameraPose pose;
  ReferenceImage truth, truth_low;
  std::vector<uint8_t> gl_default;
};

struct Knob {
  std::string knob;
  PrefilterOptions po;
  size_t levels_made = 0;
  int face_made = 0;
  std::vector<double> prefilter_ms;
  double mean = 0.0, max = 0.0, mean_metal = 0.0, mean_dielectric = 0.0, worst_sphere_mean = 0.0;
};

class PbrSweep {
 public:
  PbrSweep(std::string out, std::string source)
      : out_(std::move(out)),
        source_(std::move(source)) {}

  int run() {
    fs::create_directories(out_);
    std::string err;
    context_ = createHeadlessContext("osmesa", &err);
    if (!context_ || !renderer_.init(&err)) {
      std::cerr << "no GL context: " << err << "\n";
      return 3;
    }
    std::cerr << "pbr sweep: " << context_->description() << "\n";
    std::printf("renderer: %s\n", context_->description().c_str());
    if (!loadSpheres()) return 2;
    irradianceAlone();
    knobs();
    writeSpheres();
    writeKnobs();
    writeMontage();
    return 0;
  }

 private:
  bool loadSpheres() {
    for (const char* kind : {"dielectric", "metal"})
      for (const char* r : {"000", "025", "050", "075", "100"}) {
        Sphere s;
        s.name = std::string("pbr_") + kind + "_r" + r;
        LoadError le;
        if (!loadScene(source_ + "/samples/pbr/" + s.name + ".gltf", LoadOptions{}, &s.scene, &le)) {
          std::cerr << le.message << "\n";
          return false;
        }
        const Material& m = s.scene.materials.at(0);
        s.metallic = m.metallic_factor;
        s.roughness = m.roughness_factor;
        std::vector<NamedPose> poses;
        std::string err;
        if (!selectCameras(s.scene, "", 1.0, &poses, &err) || !fitSphere(s.scene, 1e-3, &s.fit, &err)) {
          std::cerr << s.name << ": " << err << "\n";
          return false;
        }
        s.pose = poses[0].pose;
        RenderSettings rs = settings();
        rs.spp = kTruthSpp;
        auto t = Clock::now();
        if (!renderReference(s.scene, s.fit, rs, s.pose, kSize, kSize, kTruthSsaa, &s.truth, &err)) {
          std::cerr << s.name << ": " << err << "\n";
          return false;
        }
        const double truth_ms = msSince(t);
        // The test's quality (--ssaa 2 --spp 128) at this size: how noisy such a truth is.
        rs.spp = 128;
        t = Clock::now();
        renderReference(s.scene, s.fit, rs, s.pose, kSize, kSize, 2, &s.truth_low, &err);
        std::fprintf(stderr, "%s: truth %.0f ms (ssaa %d, spp %d), low %.0f ms\n", s.name.c_str(), truth_ms,
                     kTruthSsaa, kTruthSpp, msSince(t));
        spheres_.push_back(std::move(s));
      }
    return true;
  }

  static RenderSettings settings() {
    RenderSettings rs;
    rs.shading = Shading::Pbr;
    rs.background.mode = BackgroundMode::Env;
    return rs;
  }

  std::vector<uint8_t> renderGl(Scene& scene, const CameraPose& pose) {
    std::string err;
    OffscreenTarget target;
    if (!renderer_.setScene(scene, settings(), &err) || !target.create(kSize, kSize, 0, &err)) {
      std::cerr << err << "\n";
      std::exit(3);
    }
    renderer_.draw(cameraMatrices(pose, kSize, kSize, renderer_.reversedZ()), target.drawFramebuffer(), kSize,
                   kSize);
    return target.readRgba();
  }

  // The irradiance alone: E(n) from the light's irradianceCoefficients and from
  // projectIrradianceSH of its faces against a brute-force sum over every texel of the faces
  // (exact texel solid angles), at 2000 directions spread over the sphere (cube frame).
  void irradianceAlone() {
    const Environment& env = *spheres_[0].scene.environment;
    const std::array<Image, 6> faces = resampleFaces(env.faces, env.faces[0].width);
    const int n = faces[0].width;
    struct Texel {
      glm::dvec3 w, l;
    };
    std::vector<Texel> texels;
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          // The exact solid angle of the texel: the area integral of (1 + s^2 + t^2)^-3/2.
          auto area = [](double s, double t) { return std::atan2(s * t, std::sqrt(s * s + t * t + 1.0)); };
          const double s0 = -1.0 + 2.0 * x / n, s1 = -1.0 + 2.0 * (x + 1) / n;
          const double t0 = -1.0 + 2.0 * y / n, t1 = -1.0 + 2.0 * (y + 1) / n;
          const double omega = area(s1, t1) - area(s0, t1) - area(s1, t0) + area(s0, t0);
          const float* p = &faces[size_t(f)].pixelsf[(size_t(y) * size_t(n) + size_t(x)) * 3];
          texels.push_back({glm::normalize(cubeFaceDirection(f, (s0 + s1) / 2, (t0 + t1) / 2)),
                            glm::dvec3(p[0], p[1], p[2]) * omega});
        }
    const SH9 projected = projectIrradianceSH(env.faces);
    const auto t = Clock::now();
    double max_e = 0.0, err_light = 0.0, err_proj = 0.0, sum_light = 0.0, sum_proj = 0.0, max_rel = 0.0;
    const int dirs = 2000;
    std::vector<std::pair<glm::dvec3, glm::dvec3>> results;
    for (int i = 0; i < dirs; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / dirs, r = std::sqrt(1.0 - z * z), phi = 2.39996322972865332 * i;
      const glm::dvec3 d(r * std::cos(phi), r * std::sin(phi), z);
      glm::dvec3 e(0.0);
      for (const Texel& tx : texels) e += tx.l * std::max(0.0, glm::dot(d, tx.w));
      results.push_back({d, e});
      max_e = std::max({max_e, e.x, e.y, e.z});
    }
    const double brute_ms = msSince(t);
    for (const auto& [d, e] : results) {
      const glm::dvec3 a = evalIrradianceSH(*env.irradiance_sh, d), b = evalIrradianceSH(projected, d);
      for (int c = 0; c < 3; ++c) {
        err_light = std::max(err_light, std::abs(a[c] - e[c]));
        err_proj = std::max(err_proj, std::abs(b[c] - e[c]));
        sum_light += std::abs(a[c] - e[c]) / (3.0 * dirs);
        sum_proj += std::abs(b[c] - e[c]) / (3.0 * dirs);
        max_rel = std::max(max_rel, std::abs(b[c] - e[c]) / e[c]);
      }
    }
    std::ofstream md(out_ + "/pbr-sh9.md");
    char line[512];
    std::snprintf(line, sizeof line,
                  "| E(n) from | mean abs error | max abs error | max / largest E | largest relative error |\n"
                  "|---|---|---|---|---|\n"
                  "| the light's irradianceCoefficients | %.4f | %.4f | %.2f %% | |\n"
                  "| projectIrradianceSH of its faces | %.4f | %.4f | %.2f %% | %.2f %% |\n\n"
                  "Brute force: %zu texels x %d directions, %.0f ms; largest E %.3f (linear, intensity 1).\n",
                  sum_light, err_light, 100.0 * err_light / max_e, sum_proj, err_proj, 100.0 * err_proj / max_e,
                  100.0 * max_rel, texels.size(), dirs, brute_ms, max_e);
    md << line;
    std::printf("%s", line);
  }

  void knobs() {
    const PrefilterOptions base;
    std::vector<Knob> ks;
    auto add = [&](const char* name, PrefilterOptions po) {
      Knob k;
      k.knob = name;
      k.po = po;
      ks.push_back(k);
    };
    add("default", base);
    for (int v : {4, 8, 16, 32, 128, 256}) {
      PrefilterOptions po = base;
      po.samples = v;
      add("samples", po);
    }
    for (int v : {16, 32, 64}) {
      PrefilterOptions po = base;
      po.face_size = v;
      add("face", po);
    }
    for (int v : {2, 3, 4, 5, 7, 8}) {
      PrefilterOptions po = base;
      po.levels = v;
      add("levels", po);
    }
    // Rounds over all configurations, so that a drift of the shared machine spreads over all.
    for (int round = 0; round < kRounds; ++round)
      for (Knob& k : ks) {
        Environment env = *spheres_[0].scene.environment;
        env.rough_levels.clear();
        PrefilterInfo info;
        const auto t = Clock::now();
        prefilterEnvironment(&env, k.po, &info);
        k.prefilter_ms.push_back(msSince(t));
        k.levels_made = env.rough_levels.size();
        k.face_made = env.rough_levels.empty() ? 0 : env.rough_levels[0][0].width;
        if (round == 0) measure(&k, env);
      }
    knobs_ = std::move(ks);
  }

  void measure(Knob* k, const Environment& env) {
    int metals = 0, dielectrics = 0;
    for (Sphere& s : spheres_) {
      Scene scene = s.scene;
      scene.environment->rough_levels = env.rough_levels;
      PrepareInfo info;
      prepareEnvironment(&scene, settings(), PrepareOptions{}, &info);  // the SH and table; levels kept
      std::vector<uint8_t> gl = renderGl(scene, s.pose);
      const Errors e = compare(gl, s.truth, s.fit, s.pose);
      k->mean += e.mean / double(spheres_.size());
      k->max = std::max(k->max, e.max);
      k->worst_sphere_mean = std::max(k->worst_sphere_mean, e.mean);
      if (s.metallic > 0.5) {
        k->mean_metal += e.mean;
        ++metals;
      } else {
        k->mean_dielectric += e.mean;
        ++dielectrics;
      }
      if (k->knob == "default") {
        s.gl_default = gl;
        default_errors_.push_back(e);
      }
    }
    k->mean_metal /= std::max(1, metals);
    k->mean_dielectric /= std::max(1, dielectrics);
    std::fprintf(stderr, "%s samples %d face %d levels %d: mean %.2f max %.0f\n", k->knob.c_str(), k->po.samples,
                 k->po.face_size, k->po.levels, k->mean, k->max);
  }

  void writeSpheres() {
    std::ofstream md(out_ + "/pbr-spheres.md");
    md << "| sphere | metallic | roughness | mean | p99 | max | mean, linear | n.v < 0.3: mean / max (pixels) "
          "| n.v >= 0.3: mean / max | truth's own noise at --ssaa 2 --spp 128: mean |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < spheres_.size(); ++i) {
      const Sphere& s = spheres_[i];
      const Errors& e = default_errors_[i];
      const Errors noise = compare(s.truth_low.rgba, s.truth, s.fit, s.pose);
      char line[512];
      std::snprintf(line, sizeof line, "| %s | %.0f | %.2f | %.2f | %.0f | %.0f | %.4f | %.2f / %.0f (%d) | %.2f / %.0f | %.2f |\n",
                    s.name.c_str(), s.metallic, s.roughness, e.mean, e.p99, e.max, e.linear_mean, e.mean_grazing,
                    e.max_grazing, e.grazing, e.mean_facing, e.max_facing, noise.mean);
      md << line;
      std::printf("%s", line);
    }
  }

  void writeKnobs() {
    std::ofstream csv(out_ + "/pbr-knobs.csv"), md(out_ + "/pbr-knobs.md");
    csv << "knob,samples,face_size,levels,face_made,levels_made,prefilter_ms_median,prefilter_ms_min,"
           "prefilter_ms_max,mean_levels,mean_dielectric,mean_metal,worst_sphere_mean,max_levels\n";
    md << "| knob | samples | face size (made) | levels (made) | prefilter ms median [min, max] | mean error | "
          "dielectrics | metals | worst sphere's mean | max |\n|---|---|---|---|---|---|---|---|---|---|\n";
    std::vector<std::pair<int, std::string>> dat[3];
    std::vector<const Knob*> order;
    for (const Knob& k : knobs_) order.push_back(&k);
    std::stable_sort(order.begin(), order.end(), [](const Knob* a, const Knob* b) {
      if (a->knob != b->knob) return a->knob < b->knob;
      return a->po.samples + a->po.face_size + a->po.levels < b->po.samples + b->po.face_size + b->po.levels;
    });
    for (const Knob* k : order) {
      const TimingSummary t = summarizeTimings(k->prefilter_ms);
      char line[512];
      std::snprintf(line, sizeof line, "%s,%d,%d,%d,%d,%zu,%.1f,%.1f,%.1f,%.3f,%.3f,%.3f,%.3f,%.0f\n", k->knob.c_str(),
                    k->po.samples, k->po.face_size, k->po.levels, k->face_made, k->levels_made, t.median, t.min,
                    t.max, k->mean, k->mean_dielectric, k->mean_metal, k->worst_sphere_mean, k->max);
      csv << line;
      std::snprintf(line, sizeof line, "| %s | %d | %d (%d) | %d (%zu) | %.0f [%.0f, %.0f] | %.2f | %.2f | %.2f | %.2f | %.0f |\n",
                    k->knob.c_str(), k->po.samples, k->po.face_size, k->face_made, k->po.levels, k->levels_made,
                    t.median, t.min, t.max, k->mean, k->mean_dielectric, k->mean_metal, k->worst_sphere_mean, k->max);
      md << line;
      std::printf("%s", line);
      // Each knob's curve includes the default point.
      const char* names[3] = {"samples", "face", "levels"};
      const int values[3] = {k->po.samples, k->po.face_size, k->po.levels};
      for (int i = 0; i < 3; ++i)
        if (k->knob == names[i] || k->knob == "default") {
          std::snprintf(line, sizeof line, "%d %.1f %.1f %.1f %.3f %.3f\n", values[i], t.median, t.min, t.max, k->mean,
                        k->worst_sphere_mean);
          dat[i].push_back({values[i], line});
        }
    }
    const char* files[3] = {"/pbr-knobs-samples.dat", "/pbr-knobs-face.dat", "/pbr-knobs-levels.dat"};
    for (int i = 0; i < 3; ++i) {
      std::sort(dat[i].begin(), dat[i].end());
      std::ofstream f(out_ + files[i]);
      for (const auto& row : dat[i]) f << row.second;
    }
  }

  // GL (default knobs) above the truth, dielectrics then metals, roughness rising to the right.
  void writeMontage() {
    const int cols = 5, rows = 4, w = kSize * cols, h = kSize * rows;
    std::vector<uint8_t> px(size_t(w) * size_t(h) * 4, 255);
    for (size_t i = 0; i < spheres_.size(); ++i) {
      const int col = int(i % 5), row = int(i / 5) * 2;
      for (int k = 0; k < 2; ++k) {
        const std::vector<uint8_t>& src = k == 0 ? spheres_[i].gl_default : spheres_[i].truth.rgba;
        for (int y = 0; y < kSize; ++y)
          std::copy_n(&src[size_t(y) * kSize * 4], size_t(kSize) * 4,
                      &px[(size_t((row + k) * kSize + y) * size_t(w) + size_t(col * kSize)) * 4]);
      }
    }
    std::string err;
    writeImage(out_ + "/pbr-truth.png", w, h, 4, px.data(), &err);
  }

  std::string out_, source_;
  std::unique_ptr<HeadlessContext> context_;
  Renderer renderer_;
  std::vector<Sphere> spheres_;
  std::vector<Knob> knobs_;
  std::vector<Errors> default_errors_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string out, source = GP_SOURCE_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--source" && i + 1 < argc) source = argv[++i];
    else if (out.empty() && a[0] != '-') out = a;
    else {
      std::cerr << "usage: gp_pbr_sweep OUT_DIR [--source DIR]\n";
      return 1;
    }
  }
  if (out.empty()) {
    std::cerr << "usage: gp_pbr_sweep OUT_DIR [--source DIR]\n";
    return 1;
  }
  return PbrSweep(out, source).run();
}
