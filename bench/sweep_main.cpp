// gp_sweep: error against run time of the GL path, measured against the CPU reference.
// A benchmark, not a test: it prints and writes numbers (CSV, a Markdown table, gnuplot
// data), never asserts. See docs/error-vs-time.md and bench/run_sweep.sh.
//
//   gp_sweep OUT_DIR [--quick] [--source DIR] [--cli PATH]
//
// Design (the full cartesian product is too slow on 2 llvmpipe cores):
//   tess  512 px, no AA, Parts 3 and 4, per-fragment and per-vertex normals, tetrahedron
//         levels 0-8 and UV spheres 8x4 .. 512x256
//   aa    512 px, msaa 0/4 x ssaa 1/2/4, Parts 3 and 4, on tetrahedron level 8 and on the
//         samples' 64x32 UV sphere
//   size  256 and 1024 px, {msaa 0, 4} x {ssaa 1, 2}, Parts 3 and 4, tetrahedron level 8
//   e2e   the gltf-preview binary as a subprocess (process start to PNG written) on the
//         sample itself: 256/512/1024 px x (msaa, ssaa) in (0,1) (4,1) (0,2) (4,2) (0,4), Parts 3, 4,
//         3 runs each in alternating rounds
// Every configuration's error is measured against the reference at the same size and part
// (K = 4 rays per pixel), cached as PNG in OUT_DIR/ref.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gl/gl.h"
#include "image/image.h"
#include "image/metrics.h"
#include "loader.h"
#include "platform/osmesa_context.h"
#include "reference/cpu_renderer.h"
#include "render/offscreen.h"
#include "render/renderer.h"
#include "sweep_mesh.h"

extern char** environ;

namespace fs = std::filesystem;
using namespace gp;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct Config {
  std::string group;  // tess, aa, size, e2e
  std::string mesh;  // tetraN, uvSxR, sample
  int tetra_level = -1, segments = 0, rings = 0;
  int size = 512, msaa = 0, ssaa = 1, part = 4;
  bool per_vertex = false;
  // results
  int triangles = 0, samples = 0;
  std::vector<double> frame_ms;  // render: draw + glFinish, or e2e: process wall time
  double readback_ms = 0;
  Metrics all, sphere, band;
  bool pareto = false;
};

struct Reference {
  Image rgba;
  std::vector<uint8_t> coverage;
};

Image toImage(int w, int h, std::vector<uint8_t> rgba) { return Image::eightBit(w, h, 4, std::move(rgba)); }

class Sweep {
 public:
  Sweep(std::string out, std::string source, std::string cli, bool quick)
      : out_(std::move(out)),
        source_(std::move(source)),
        cli_(std::move(cli)),
        quick_(quick) {}

  int run() {
    fs::create_directories(out_ + "/ref");
    fs::create_directories(out_ + "/e2e");
    fs::create_directories(out_ + "/img");
    scene_file_ = source_ + "/samples/worksheet/worksheet.gltf";
    LoadError le;
    if (!loadScene(scene_file_, LoadOptions{}, &scene_, &le)) {
      std::cerr << le.message << "\n";
      return 2;
    }
    original_ = scene_.meshes[size_t(scene_.instances[0].mesh)].primitives[0];
    std::vector<NamedPose> poses;
    std::string err;
    if (!selectCameras(scene_, "", 1.0, &poses, &err)) {
      std::cerr << err << "\n";
      return 2;
    }
    pose_ = poses[0].pose;
    context_ = createHeadlessContext("osmesa", &err);
    if (!context_ || !renderer_.init(&err)) {
      std::cerr << "no GL context: " << err << "\n";
      return 3;
    }
    std::cerr << "sweep: " << context_->description() << "\n";
    buildConfigs();
    runGl();
    runEndToEnd();
    markPareto();
    writeOutputs();
    return 0;
  }

 private:
  void buildConfigs() {
    const int max_level = quick_ ? 5 : 8;
    std::vector<std::pair<int, int>> uv = {{8, 4}, {16, 8}, {32, 16}, {64, 32}, {128, 64}, {256, 128}, {512, 256}};
    if (quick_) uv.resize(4);
    for (int part : {3, 4})
      for (bool pv : {false, true}) {
        for (int l = 0; l <= max_level; ++l) add("tess", "tetra" + std::to_string(l), l, 0, 0, 512, 0, 1, part, pv);
        for (auto [s, r] : uv)
          add("tess", "uv" + std::to_string(s) + "x" + std::to_string(r), -1, s, r, 512, 0, 1, part, pv);
      }
    const std::string finest = "tetra" + std::to_string(max_level);
    for (int part : {3, 4})
      for (int msaa : {0, 4})
        for (int ssaa : {1, 2, 4}) {
          add("aa", finest, max_level, 0, 0, 512, msaa, ssaa, part, false);
          add("aa", "uv64x32", -1, 64, 32, 512, msaa, ssaa, part, false);
        }
    for (int part : {3, 4})
      for (int size : {256, 1024})
        for (int msaa : {0, 4})
          for (int ssaa : {1, 2}) add("size", finest, max_level, 0, 0, size, msaa, ssaa, part, false);
    for (int part : {3, 4})
      for (int size : {256, 512, 1024})
        for (auto [msaa, ssaa] : std::vector<std::pair<int, int>>{{0, 1}, {4, 1}, {0, 2}, {4, 2}, {0, 4}})
          add("e2e", "sample", -1, 0, 0, size, msaa, ssaa, part, false);
  }
  void add(std::string group, std::string mesh, int level, int segments, int rings, int size, int msaa, int ssaa,
           int part, bool per_vertex) {
    Config c;
    c.group = std::move(group);
    c.mesh = std::move(mesh);
    c.tetra_level = level;
    c.segments = segments;
    c.rings = rings;
    c.size = size;
    c.msaa = msaa;
    c.ssaa = ssaa;
    c.part = part;
    c.per_vertex = per_vertex;
    configs_.push_back(std::move(c));
  }

  const Primitive& meshFor(const Config& c) {
    auto it = meshes_.find(c.mesh);
    if (it != meshes_.end()) return it->second;
    Primitive p = c.tetra_level >= 0 ? bench::tetraSphere(c.tetra_level)
                  : c.segments > 0   ? bench::uvSphere(c.segments, c.rings)
                                     : original_;
    p.material = original_.material;
    p.path = original_.path;
    return meshes_.emplace(c.mesh, std::move(p)).first->second;
  }

  const Reference& reference(int size, int part) {
    const std::string key = std::to_string(size) + "_p" + std::to_string(part);
    auto it = refs_.find(key);
    if (it != refs_.end()) return it->second;
    const std::string png = out_ + "/ref/ref_" + key + ".png", cov = out_ + "/ref/coverage_" + std::to_string(size) + ".png";
    Reference ref;
    std::string err;
    Image cov_img;
    if (fs::exists(png) && fs::exists(cov) && readImageFile(png, &ref.rgba, &err) && readImageFile(cov, &cov_img, &err)) {
      ref.coverage = cov_img.pixels8;
    } else {
      // The reference sees the sample's own sphere: the analytic one it stands for.
      Scene& s = scene_;
      s.meshes[size_t(s.instances[0].mesh)].primitives[0] = original_;
      SphereFit fit;
      RenderSettings rs;
      rs.part = part;
      ReferenceImage img;
      const auto t = Clock::now();
      if (!fitSphere(s, 1e-3, &fit, &err) || !renderReference(s, fit, rs, pose_, size, size, 4, &img, &err)) {
        std::cerr << "reference: " << err << "\n";
        std::exit(5);
      }
      std::fprintf(stderr, "reference %dx%d part %d (K = 4): %.0f ms\n", size, size, part, msSince(t));
      writeImage(png, size, size, 4, img.rgba.data(), &err);
      writeImage(cov, size, size, 1, img.coverage.data(), &err);
      ref.rgba = toImage(size, size, img.rgba);
      ref.coverage = img.coverage;
    }
    return refs_.emplace(key, std::move(ref)).first->second;
  }

  void measure(Config* c, const Image& img) {
    const Reference& ref = reference(c->size, c->part);
    std::string err;
    const double threshold = 5.5 / 255.0;
    computeMetrics(img, ref.rgba, {}, threshold, &c->all, &err);
    computeMetrics(img, ref.rgba, makeMask(ref.coverage, c->size, c->size, {MaskKind::Sphere, 0}), threshold,
                   &c->sphere, &err);
    computeMetrics(img, ref.rgba, makeMask(ref.coverage, c->size, c->size, {MaskKind::Band, 2}), threshold,
                   &c->band, &err);
  }

  // One configuration's frames in one round: set up, warm up, time.
  bool glRound(Config* c, int frames, bool keep_image) {
    Scene& s = scene_;
    const Primitive& mesh = meshFor(*c);
    s.meshes[size_t(s.instances[0].mesh)].primitives[0] = mesh;
    c->triangles = int(mesh.indices.size() / 3);
    RenderSettings rs;
    rs.part = c->part;
    std::string err;
    rs.bench_per_vertex_normals = c->per_vertex;
    const int w = c->size * c->ssaa;
    OffscreenTarget target;
    if (!renderer_.setScene(s, rs, &err) || !target.create(w, w, c->msaa, &err)) {
      std::cerr << c->mesh << ": " << err << "\n";
      return false;
    }
    c->samples = target.samples();
    const CameraMatrices cam = cameraMatrices(pose_, w, w, renderer_.reversedZ());
    for (int i = 0; i < 2; ++i) {
      renderer_.draw(cam, target.drawFramebuffer(), w, w);
      glFinish();
    }
    for (int i = 0; i < frames; ++i) {
      const auto t = Clock::now();
      renderer_.draw(cam, target.drawFramebuffer(), w, w);
      glFinish();
      c->frame_ms.push_back(msSince(t));
    }
    if (keep_image) {
      const auto t = Clock::now();
      std::vector<uint8_t> px = downsampleRgba(target.readRgba(), w, w, c->ssaa);
      c->readback_ms = msSince(t);
      const Image img = toImage(c->size, c->size, std::move(px));
      measure(c, img);
      if (c->group != "tess" || c->mesh == "tetra0" || c->mesh == "tetra3" || c->mesh == "uv8x4")
        writeImage(out_ + "/img/" + label(*c) + ".png", c->size, c->size, 4, img.pixels8.data(), &err);
    }
    return true;
  }

  // Rounds over every configuration, so that slow drifts of a shared machine spread over all.
  void runGl() {
    const int rounds = 3, frames = quick_ ? 3 : 7;
    for (int r = 0; r < rounds; ++r) {
      const auto t = Clock::now();
      for (Config& c : configs_)
        if (c.group != "e2e") glRound(&c, frames, r == rounds - 1);
      std::fprintf(stderr, "GL round %d/%d: %.1f s\n", r + 1, rounds, msSince(t) / 1000.0);
    }
  }

  double runProcess(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const auto t = Clock::now();
    if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) return -1;
    int status = 0;
    waitpid(pid, &status, 0);
    const double ms = msSince(t);
    posix_spawn_file_actions_destroy(&fa);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? ms : -1;
  }

  void runEndToEnd() {
    const int rounds = quick_ ? 2 : 3;
    for (int r = 0; r < rounds; ++r) {
      for (Config& c : configs_) {
        if (c.group != "e2e") continue;
        const std::string png = out_ + "/e2e/" + label(c) + ".png";
        const double ms = runProcess({cli_, "render", scene_file_, "--size", std::to_string(c.size), "--msaa",
                                      std::to_string(c.msaa), "--ssaa", std::to_string(c.ssaa), "--part",
                                      std::to_string(c.part), "-q", "-o", png});
        if (ms < 0) {
          std::cerr << "e2e " << label(c) << ": gltf-preview failed\n";
          continue;
        }
        c.frame_ms.push_back(ms);
        if (r == rounds - 1) {
          Image img;
          std::string err;
          c.triangles = int(original_.indices.size() / 3);
          // What an OffscreenTarget allocates for this request (the in-process rows know).
          for (const Config& g : configs_)
            if (g.group != "e2e" && g.msaa == c.msaa && !g.frame_ms.empty()) c.samples = g.samples;
          if (readImageFile(png, &img, &err)) measure(&c, img);
        }
      }
      std::fprintf(stderr, "end-to-end round %d/%d done\n", r + 1, rounds);
    }
  }

  // Pareto front per part and output size over the in-process GL rows: no other row of the
  // same part and size is both faster and more accurate (RMSE over all pixels). Errors at
  // different sizes are against different references, so they are not ranked together.
  void markPareto() {
    for (Config& a : configs_) {
      if (a.group == "e2e" || a.frame_ms.empty()) continue;
      const double ta = summarizeTimings(a.frame_ms).median;
      a.pareto = true;
      for (const Config& b : configs_) {
        if (&a == &b || b.group == "e2e" || b.part != a.part || b.size != a.size || b.frame_ms.empty()) continue;
        const double tb = summarizeTimings(b.frame_ms).median;
        if (tb <= ta && b.all.rmse <= a.all.rmse && (tb < ta || b.all.rmse < a.all.rmse)) {
          a.pareto = false;
          break;
        }
      }
    }
  }

  static std::string label(const Config& c) {
    std::ostringstream s;
    s << c.group << "_" << c.mesh << "_" << c.size << "_msaa" << c.msaa << "_ssaa" << c.ssaa << "_p" << c.part
      << (c.per_vertex ? "_vertex" : "");
    return s.str();
  }

  void writeOutputs() {
    std::ofstream csv(out_ + "/error-vs-time.csv");
    csv << "group,mesh,triangles,size,msaa,msaa_samples,ssaa,normals,part,time_kind,time_ms_median,time_ms_min,"
           "time_ms_max,frames,readback_ms,rmse,psnr_db,max_error,over_5_percent,ssim,rmse_sphere,ssim_sphere,"
           "rmse_band2,ssim_band2,pareto\n";
    char line[1024];
    for (const Config& c : configs_) {
      const TimingSummary t = summarizeTimings(c.frame_ms);
      std::snprintf(line, sizeof line,
                    "%s,%s,%d,%d,%d,%d,%d,%s,%d,%s,%.3f,%.3f,%.3f,%d,%.2f,%.6f,%.3f,%.5f,%.4f,%.5f,%.6f,%.5f,%.6f,%.5f,%s\n",
                    c.group.c_str(), c.mesh.c_str(), c.triangles, c.size, c.msaa, c.samples, c.ssaa,
                    c.per_vertex ? "vertex" : "fragment", c.part, c.group == "e2e" ? "process" : "render", t.median,
                    t.min, t.max, int(t.count), c.readback_ms, c.all.rmse, c.all.psnr, c.all.max_error, c.all.over_percent,
                    c.all.ssim, c.sphere.rmse, c.sphere.ssim, c.band.rmse, c.band.ssim, c.pareto ? "yes" : "no");
      csv << line;
    }
    csv.close();
    // Markdown: the columns a reader compares; the CSV has the rest.
    std::ofstream md(out_ + "/error-vs-time-table.md");
    md << "| group | mesh | triangles | size | msaa (allocated) | ssaa | normals | part | time ms median [min, max] "
          "| RMSE x255 | PSNR dB | max x255 | > 5/255 % | SSIM | RMSE band:2 x255 | Pareto |\n"
          "|---|---|---:|---:|---:|---:|---|---:|---|---:|---:|---:|---:|---:|---:|---|\n";
    for (const Config& c : configs_) {
      const TimingSummary t = summarizeTimings(c.frame_ms);
      std::snprintf(line, sizeof line,
                    "| %s | %s | %d | %d | %d (%d) | %d | %s | %d | %s %.1f [%.1f, %.1f] | %.2f | %.2f | %.0f | %.2f | "
                    "%.4f | %.2f | %s |\n",
                    c.group.c_str(), c.mesh.c_str(), c.triangles, c.size, c.msaa, c.samples, c.ssaa,
                    c.per_vertex ? "vertex" : "fragment", c.part, c.group == "e2e" ? "process" : "render", t.median,
                    t.min, t.max, c.all.rmse * 255.0, c.all.psnr, c.all.max_error * 255.0, c.all.over_percent,
                    c.all.ssim, c.band.rmse * 255.0, c.pareto ? "**yes**" : "");
      md << line;
    }
    // gnuplot data: one block per series (time, rmse x255, label), separated by two blank lines.
    for (int part : {3, 4}) {
      std::ofstream dat(out_ + "/plot_p" + std::to_string(part) + ".dat");
      auto series = [&](const std::string& name, auto pred, bool sort_by_time) {
        std::vector<const Config*> rows;
        for (const Config& c : configs_)
          if (c.part == part && !c.frame_ms.empty() && pred(c)) rows.push_back(&c);
        if (sort_by_time)
          std::sort(rows.begin(), rows.end(),
                    [](auto* a, auto* b) { return summarizeTimings(a->frame_ms).median < summarizeTimings(b->frame_ms).median; });
        dat << "# " << name << "\n";
        for (const Config* c : rows)
          dat << summarizeTimings(c->frame_ms).median << " " << c->all.rmse * 255.0 << " " << c->mesh << "/m" << c->msaa << "s"
              << c->ssaa << " " << c->triangles << "\n";
        if (rows.empty()) dat << "nan nan none 0\n";
        dat << "\n\n";
      };
      series(
          "tess tetra fragment", [](const Config& c) { return c.group == "tess" && c.tetra_level >= 0 && !c.per_vertex; }, false);
      series(
          "tess tetra vertex", [](const Config& c) { return c.group == "tess" && c.tetra_level >= 0 && c.per_vertex; }, false);
      series(
          "tess uv fragment", [](const Config& c) { return c.group == "tess" && c.segments > 0 && !c.per_vertex; }, false);
      series(
          "tess uv vertex", [](const Config& c) { return c.group == "tess" && c.segments > 0 && c.per_vertex; }, false);
      series(
          "aa finest tetra", [](const Config& c) { return c.group == "aa" && c.tetra_level >= 0; }, false);
      series(
          "aa uv64x32", [](const Config& c) { return c.group == "aa" && c.segments > 0; }, false);
      series(
          "size 256", [](const Config& c) { return c.group == "size" && c.size == 256; }, false);
      series(
          "size 1024", [](const Config& c) { return c.group == "size" && c.size == 1024; }, false);
      series(
          "pareto 512", [](const Config& c) { return c.pareto && c.size == 512; }, true);
      series(
          "e2e 256", [](const Config& c) { return c.group == "e2e" && c.size == 256; }, false);
      series(
          "e2e 512", [](const Config& c) { return c.group == "e2e" && c.size == 512; }, false);
      series(
          "e2e 1024", [](const Config& c) { return c.group == "e2e" && c.size == 1024; }, false);
    }
    // Tessellation order: least squares of log RMSE against log triangles over the coarse
    // levels (below, the no-AA floor of aliasing and mip filtering takes over).
    std::ofstream fit(out_ + "/tessellation-fit.txt");
    for (int part : {3, 4})
      for (const char* family : {"tetra", "uv"})
        for (const char* metric : {"all", "band2"}) {
          std::vector<std::pair<double, double>> pts;
          for (const Config& c : configs_)
            if (c.group == "tess" && c.part == part && !c.per_vertex && c.mesh.rfind(family, 0) == 0 &&
                c.triangles <= 5000)
              pts.push_back({std::log(double(c.triangles)), std::log(std::string(metric) == "all" ? c.all.rmse : c.band.rmse)});
          if (pts.size() < 2) continue;
          double sx = 0, sy = 0, sxx = 0, sxy = 0;
          for (auto [x, y] : pts) sx += x, sy += y, sxx += x * x, sxy += x * y;
          const double n = double(pts.size());
          const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
          std::snprintf(line, sizeof line, "part %d %s %s: RMSE ~ N^%.3f over %d meshes with N <= 5000 triangles\n",
                        part, family, metric, slope, int(pts.size()));
          fit << line;
          std::fputs(line, stderr);
        }
  }

  std::string out_, source_, cli_;
  bool quick_ = false;
  std::string scene_file_;
  Scene scene_;
  Primitive original_;
  CameraPose pose_;
  std::unique_ptr<HeadlessContext> context_;
  Renderer renderer_;
  std::vector<Config> configs_;
  std::map<std::string, Primitive> meshes_;
  std::map<std::string, Reference> refs_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: gp_sweep OUT_DIR [--quick] [--source DIR] [--cli PATH]\n";
    return 1;
  }
  std::string source = GP_SOURCE_DIR, cli = GP_CLI;
  bool quick = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--source" && i + 1 < argc) source = argv[++i];
    else if (a == "--cli" && i + 1 < argc) cli = argv[++i];
    else {
      std::cerr << "gp_sweep: unknown argument " << a << "\n";
      return 1;
    }
  }
  return Sweep(argv[1], source, cli, quick).run();
}
