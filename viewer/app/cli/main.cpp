// gltf-preview: the headless tool (render, thumbnail, compare, info, view).
// It never links GLFW; `view` execs gltf-preview-view from beside this executable.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "cli/atomic_write.h"
#include "cli/batch.h"
#include "cli/info_command.h"
#include "cli/manifest.h"
#include "cli/report_merge.h"
#include "cli/sandbox.h"
#include "cli/shader_cache.h"
#include "cli/supervisor.h"
#include "environment/prefilter.h"
#include "extension.h"
#include "image/image.h"
#include "image/metrics.h"
#include "image_levels.h"
#include "loader.h"
#include "malloc_tunables.h"
#include "options.h"
#include "plan/environment_prep.h"
#include "platform/headless_context.h"
#include "reference/cpu_renderer.h"
#include "render/offscreen.h"
#include "render/renderer.h"
#include "render/window_target.h"

#ifndef GP_VERSION
#define GP_VERSION "0.0.0"
#endif

namespace fs = std::filesystem;
using namespace gp;

namespace {

using namespace gp::exit_code;

// The deadline of `thumbnail` without --timeout: under the 8 s after which file managers'
// thumbnailer hosts give up, so that the tool stops its worker and exits 6 first.
constexpr double kThumbnailTimeoutS = 7.0;

const char* kHelp = R"(gltf-preview: glTF material preview with the environment- and bump-mapping worksheet path

Usage:
  gltf-preview render SCENE... [-o FILE | --out-dir DIR] [options]
  gltf-preview view SCENE [options] [--screenshot FILE --frames N]
  gltf-preview thumbnail -s SIZE INPUT OUTPUT
  gltf-preview compare A.png B.png [--tolerance L,P] [--mask sphere|background|band:N]
  gltf-preview info SCENE [--scene N] [--part 1..4] [--shading S] [--tangent-frame F]
                          [--env DIR|none] [--env-size N] [--limit L] [--background B]
                          [--exposure EV] [--tonemap T] [--roughness] [--size WxH] [--ssaa N]
                          [--camera C]
                          counts, image sizes and the mip level render decodes each image at
                          for these options (the finest one its views can read), extensions,
                          world bounds, the environment (kind, source, face size), each primitive's
                          tangent frame and full shader variant (every define the renderer
                          compiles for these options) and the background quad's, and the
                          warnings, as JSON on stdout
  gltf-preview report merge A.json B.json ... -o ALL.json
                          one --report from a batch's shards: every file, the totals and the
                          most severe exit code; a shard report that is missing or unreadable
                          is named and the merge exits 2
  gltf-preview --help | --version

Options:
  -o FILE                 output image (format from the extension, PNG by default)
  --out-dir DIR           write DIR/{stem}.png for each scene
  --size WxH | N          output size in pixels (default 512x512)
  --scene N               glTF scene (default: the file's default scene, else 0)
  --camera N|auto|all     glTF camera index, the auto camera, or every camera (adds .cam{N})
                          (default: the scene's first camera node, else auto)
  --part 1..4             worksheet part: 1 cube lookup by normal, 2 plus background,
                          3 mirror reflection, 4 bump-mapped mirror (default 4)
  --shading auto|worksheet|pbr
                          worksheet: the worksheet's mirror path (Parts 1-4); pbr: glTF
                          metallic-roughness lit by the environment (diffuse from 9 SH irradiance
                          coefficients, specular from the prefiltered environment and a split-sum
                          table; occlusion, emission, COLOR_0); auto (default): per material,
                          worksheet for a perfect mirror (metallic 1, roughness 0, no
                          metallicRoughness texture) or extras.tangentFrame "worksheet", else pbr.
                          An explicit --part N means worksheet; pbr shades Parts 3 and 4 only
  --spp N                 --renderer cpu only: environment samples per ray of its pbr integrator
                          (refused by the GL renderer, info and the window, exit 1)
  --tangent-frame auto|worksheet|uv|gltf
                          bump-mapping frame (default auto: the material's extras.tangentFrame,
                          else TANGENT when present, else UV-generated)
  --env DIR|FILE|none     six faces px nx py ny pz nz (or posx ... negz; PNG, JPEG, HDR or EXR)
                          in GL face order, a 2:1 panorama (.hdr .exr .png .jpg; its centre column
                          faces -Z), or no environment (default: the scene's EXT_lights_image_based
                          light, else the built-in analytic sky)
  --env-size N            cube face size of --env (default: a panorama's width / 4, a folder's
                          own size)
  --env-rotate DEG        turn background and reflections about +Y, counter-clockwise seen from
                          above (default 0)
  --exposure EV           scale the linear colour by 2^EV before tone mapping (default 0)
  --tonemap none|clamp|neutral
                          before the sRGB encode: none (the encode's clamp), clamp, or Khronos
                          PBR Neutral (default none)
  --roughness             worksheet path: a material with roughness > 0 reflects a GGX-prefiltered
                          environment (default off: every worksheet surface is a perfect mirror;
                          pbr always uses the material's roughness)
  --no-cache              do not read or write the prefilter cache
                          ($XDG_CACHE_HOME/gltf-preview, else ~/.cache/gltf-preview)
  --background env|none|#rrggbb
                          behind the scene: the environment, transparent, or a colour
                          (default: Part 1 #000000, Parts 2-4 env; an explicit env is drawn
                          in Part 1 too)
  --msaa N                multisample count (default 0: docs/error-vs-time.md)
  --ssaa N                supersampling factor per axis, averaged in linear light (default 2:
                          docs/error-vs-time.md; thumbnail 4; --renderer cpu: 4 x 4 rays)
                          Both are lowered, with a warning, to what the GL context allows
                          (its largest framebuffer and sample count); a --size over that
                          largest framebuffer exits 1
  --reference FILE        compare with an expected image; on a mismatch write {out}.actual.png
                          and {out}.diff.png beside the output and exit 4 (an image of another
                          size is a mismatch too: exit 4, both sizes named)
  --tolerance L,P         fail when more than P % of pixels differ by more than L/255 in some
                          RGB channel (default 5,0.1)
  --backend auto|osmesa|egl
                          headless context (default auto: OSMesa, else EGL); a backend asked for
                          by name that cannot start exits 3
  --timings               stage timings as one JSON object on stderr (with the backend used, and
                          the counts of GL contexts made, shader variants compiled, images decoded,
                          --env environments decoded and cube maps uploaded); under a supervisor
                          (thumbnail, --timeout, --sandbox on) one object per file's worker
                          ("process": "worker", its stages and its own total) and one of the
                          supervisor ("process": "supervisor", the whole run's total)
  -j N                    a batch over N worker processes, each with its own context (default 1)
  --report FILE           per-file status and timings of a batch as JSON (and, for files rendered
                          without a worker each, the environments decoded and uploaded and the
                          shader variants compiled for it: a shared --env once per worker)
  --shard K/N             render only this task's share of the inputs (0 <= K < N): those whose
                          path relative to its folder or list hashes to K; N tasks together
                          render each input of the batch once, under the same names
  --skip-unchanged        skip an input whose output is as the last run left it and whose scene,
                          referenced files, --env and pixel options are unchanged (hashes in
                          DIR/.gltf-preview-manifest.json; .shard-K-of-N.json with --shard)
  Images, reports and manifests are written to a temporary file beside them and renamed into
  place: a reader sees the old file or the new one, never a partial one.
  SCENE may be a folder (its .gltf/.glb files, recursively) or a list file (@FILE, *.txt,
  *.list: one path per line); a batch prints a progress line on a terminal and a summary.
  --timeout SECONDS       render each SCENE in a worker process and stop it after SECONDS:
                          exit 6; a worker that crashes exits 3; the batch goes on either way
                          (thumbnail: always a worker, default 7)
  --sandbox auto|on|off   confine each worker with Landlock (reads the asset's folder, --env,
                          --reference and the caches; writes its outputs) and seccomp (no
                          network socket, execve, ptrace, process_vm_*, io_uring); a denied call
                          exits 3 "sandbox violation: CALL". auto (default): in every worker
                          (--timeout, thumbnail), with one warning for what the kernel lacks;
                          on: a worker per file even without --timeout, exit 3 where the kernel
                          lacks Landlock or seccomp; off: none. thumbnail is always auto
  --limit file=MB,buffer=MB,pixels=N,decoded=MB
                          raise the input limits (defaults file=256, buffer=256,
                          pixels=67108864, decoded=1024; see docs/limits.md): over one, exit 2
  --renderer gl|cpu       gl (default), or cpu: the analytic CPU reference renderer (spheres only,
                          exit 5 otherwise; --ssaa N gives N x N rays per pixel, default 4;
                          --exposure, --tonemap and --env-rotate as on the GL path; --roughness,
                          --msaa and --backend are refused by name, exit 5)
  --mask sphere|background|band:N
                          compare only: count the sphere, the background, or every pixel farther
                          than N pixels from the silhouette (coverage from the alpha of A, else B:
                          a --background none render)
  -q | -v                 fewer / more messages on stderr
  -h, --help              this text
  --version               the version

Exit codes: 0 success, 1 usage, 2 input (unreadable, invalid, over a limit), 3 GL or context
failure, a crashed worker or a sandbox violation, 4 reference or compare mismatch, 5 unsupported
feature, 6 timeout, 7 output not written.
)";

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

struct Timings {
  std::map<std::string, double> ms;
  std::string backend;  // the headless context that rendered, "" when none was made
  // "main" (everything in this process), "worker" (one file's supervised worker) or
  // "supervisor" (the process that ran the workers: only its total is its own).
  const char* process = "main";
  // Counts over the whole run: GL contexts made, shader variants compiled, images decoded.
  // A batch in one process makes one context and compiles each variant once.
  int gl_contexts = 0, shader_variants = 0, images_decoded = 0;
  // --env environments decoded and cube maps uploaded: once each for a batch sharing one.
  int environment_decodes = 0, environment_uploads = 0;
  // For --timings alone, read when the process starts (Headless's constructor), before a
  // sandboxed worker loses /sys.
  bool free_page_reporting = false;
  void add(const std::string& k, double v) { ms[k] += v; }
  std::string json() const {
    std::ostringstream s;
    s << "{\"backend\": \"" << backend << "\", \"process\": \"" << process << "\"";
    bool first = false;
    for (const char* k : {"parse", "image_decode", "prefilter", "gl_context", "sandbox", "shader_compile", "upload",
                          "render", "readback", "encode", "total"}) {
      auto it = ms.find(k);
      s << (first ? "" : ", ") << "\"" << k << "\": " << (it == ms.end() ? 0.0 : it->second);
      first = false;
    }
    s << ", \"gl_contexts\": " << gl_contexts << ", \"shader_variants\": " << shader_variants
      << ", \"images_decoded\": " << images_decoded << ", \"environment_decodes\": " << environment_decodes
      << ", \"environment_uploads\": " << environment_uploads
      << ", \"malloc_huge_pages\": " << (mallocOnHugePages() ? "true" : "false")
      << ", \"free_page_reporting\": " << (free_page_reporting ? "true" : "false")
      << ", \"malloc_tunables\": " << nlohmann::json(mallocTunablesInUse()).dump()
      << ", \"prefault_audit\": " << (prefaultInUse() ? "true" : "false") << "}";
    return s.str();
  }
};

bool isJpeg(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".jpg" || ext == ".jpeg";
}

std::string withSuffix(const std::string& path, const std::string& suffix) {
  fs::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

// {out} of cli.md: the output path without its extension.
std::string stemPath(const std::string& path) {
  fs::path p(path);
  return (p.parent_path() / p.stem()).string();
}

class Headless {
 public:
  explicit Headless(const Options& o)
      : o_(o) {
    if (o_.timings) timings_.free_page_reporting = freePageReporting(kVirtioDevices);
  }

  int run() {
    const auto t0 = Clock::now();
    if (o_.inputs.empty()) return usage("render needs at least one SCENE");
    std::vector<std::string> inputs, keys;
    std::string err;
    if (!expandInputs(o_.inputs, &inputs, &err, &keys)) {
      std::cerr << err << "\n";
      return kInput;
    }
    const bool batch = inputs.size() > 1 || inputs.size() != o_.inputs.size();
    if (!o_.output.empty() && (batch || !o_.out_dir.empty()))
      return usage("-o takes one SCENE; use --out-dir DIR for several");
    if (o_.output.empty() && o_.out_dir.empty()) return usage("render needs -o FILE or --out-dir DIR");
    if (!o_.reference.empty() && batch) return usage("--reference takes one SCENE");
    if (inputs.empty()) {
      std::cerr << o_.inputs.front() << ": no .gltf or .glb scene found\n";
      return kInput;
    }
    if (o_.skip_unchanged && !o_.reference.empty())
      return usage("--skip-unchanged does not go with --reference (a skipped file is not compared)");
    if (o_.skip_unchanged && o_.camera == "all")
      return usage("--skip-unchanged does not go with --camera all (its outputs are named after the scene is read)");
    // Names come from the whole batch, so that a shard writes what one batch would.
    if (batch) assignOutputs(inputs);
    if (o_.shard.active()) {
      std::vector<std::string> share;
      for (size_t i : shardIndices(keys, o_.shard)) share.push_back(inputs[i]);
      inputs.swap(share);
    }
    // What a killed run of ours left behind in the output and report folders.
    for (const std::string& dir : {outputDir(), o_.report.empty() ? outputDir() : parentOf(o_.report)})
      for (const std::string& f : removeStaleTemporaries(dir))
        if (o_.verbosity >= 2) std::cerr << "gltf-preview: removed " << f << ", left by a run that was stopped\n";
    if (o_.skip_unchanged) {
      std::vector<std::string> errors;
      manifest_.load(outputDir(), manifestFileName(o_.shard), &errors);
      for (const std::string& e : errors) std::cerr << "gltf-preview: " << e << "\n";
      options_hash_ = pixelOptionsHash(o_, GP_VERSION);
    }
    if (supervised() && !inputs.empty() && !prepareSandbox(inputs.front())) return kGl;
    const bool progress = o_.verbosity >= 1 && batch && isatty(2);
    size_t finished = 0;
    auto renderIndex = [&](size_t i) {
      FileRecord r;
      r.index = i;
      r.input = inputs[i];
      r.output = outputPath(inputs[i]);
      const auto t = Clock::now();
      nlohmann::json files;
      if (o_.skip_unchanged) {
        files = inputFiles(inputs[i], o_.env);
        if (const nlohmann::json* e = manifest_.find(manifestName(r.output), files, options_hash_, r.output)) {
          r.skipped = true;
          r.manifest = e->dump();
          r.ms = msSince(t);
          return r;
        }
      }
      const int decodes = env_cache_.decodes(), uploads = renderer_.environmentUploads(),
                variants = renderer_.compiledVariants();
      r.exit_code = supervised() ? renderSupervised(inputs[i]) : renderOne(inputs[i]);
      if (!supervised()) {
        // What this file cost its worker (in a supervised worker they die with it).
        r.environment_decodes = env_cache_.decodes() - decodes;
        r.environment_uploads = renderer_.environmentUploads() - uploads;
        r.shader_variants_compiled = renderer_.compiledVariants() - variants;
      }
      if (o_.skip_unchanged && r.exit_code == kOk)
        r.manifest = Manifest::entry(inputs[i], files, options_hash_, r.output).dump();
      r.ms = msSince(t);
      return r;
    };
    auto report = [&](const FileRecord& r) {
      ++finished;
      if (progress)
        std::fprintf(stderr, "\r\033[K[%zu/%zu] %s", finished, inputs.size(), inputs[r.index].c_str());
    };
    std::vector<FileRecord> records;
    if (o_.jobs > 1 && inputs.size() > 1) {
      // Each worker forks before any GL context exists here, and keeps its own context.
      records = runWorkers(o_.jobs, inputs.size(), renderIndex, report);
    } else {
      for (size_t i = 0; i < inputs.size(); ++i) {
        records.push_back(renderIndex(i));
        report(records.back());
      }
    }
    if (progress) std::fprintf(stderr, "\r\033[K");
    int code = kOk, failed = 0, skipped = 0;
    for (auto& r : records) {
      r.input = inputs[r.index];
      if (r.output.empty()) r.output = outputPath(r.input);
      if (r.exit_code != kOk) ++failed;
      if (r.skipped) ++skipped;
      code = worse(code, r.exit_code);
    }
    if (o_.skip_unchanged) code = worse(code, writeManifest(records));
    timings_.add("total", msSince(t0));
    if (batch && o_.verbosity >= 1)
      std::fprintf(stderr, "gltf-preview: %zu files, %d failed, %d rendered, %d skipped%s%s, %.2f s (%.1f files/s, -j %d)\n",
                   records.size(), failed, int(records.size()) - failed - skipped, skipped,
                   o_.shard.active() ? ", shard " : "", o_.shard.text().c_str(), timings_.ms["total"] / 1000.0,
                   1000.0 * double(records.size()) / timings_.ms["total"], o_.jobs);
    if (!o_.report.empty()) {
      std::string werr;
      if (!writeFileAtomic(o_.report, reportJson(records, timings_.ms["total"], o_.jobs, code, o_.shard.text()),
                           &werr)) {
        std::cerr << o_.report << ": cannot write the report (" << werr << ")\n";
        code = worse(code, kWrite);
      }
    }
    if (supervised()) timings_.process = "supervisor";
    if (o_.timings) std::cerr << timings_.json() << "\n";
    return code;
  }

 private:
  int usage(const std::string& m) {
    std::cerr << "gltf-preview: " << m << " (see --help)\n";
    return kUsage;
  }

  static std::string parentOf(const std::string& path) {
    const std::string p = fs::path(path).parent_path().string();
    return p.empty() ? "." : p;
  }

  // The folder of the outputs: --out-dir, else the folder of -o.
  std::string outputDir() const { return o_.out_dir.empty() ? parentOf(o_.output) : o_.out_dir; }

  // An output's name in the manifest: its path below the output folder.
  std::string manifestName(const std::string& output) const {
    return fs::path(output).lexically_relative(outputDir()).generic_string();
  }

  // --skip-unchanged: this task's manifest file, with the entries of its files rendered or
  // skipped now and those its last run left for files not in this run. Exit 7 when it
  // cannot be written.
  int writeManifest(const std::vector<FileRecord>& records) {
    std::map<std::string, nlohmann::json> entries = manifest_.ownEntries();
    for (const auto& r : records) {
      const std::string name = manifestName(r.output);
      entries.erase(name);
      if (r.exit_code != kOk || r.manifest.empty()) continue;
      const auto j = nlohmann::json::parse(r.manifest, nullptr, false);
      if (j.is_object()) entries[name] = j;
    }
    const std::string path = (fs::path(outputDir()) / manifestFileName(o_.shard)).string();
    std::string err;
    if (writeFileAtomic(path, manifestJson(entries, GP_VERSION), &err)) return kOk;
    std::cerr << path << ": cannot write the manifest (" << err << ")\n";
    return kWrite;
  }

  // `announce`: the -v 2 line naming the context, now (or later, by announceContext).
  bool ensureContext(std::string* err, bool announce = true) {
    if (context_) return true;
    const auto t = Clock::now();
    context_ = createHeadlessContext(o_.backend, err);
    if (!context_ || !renderer_.init(err)) {
      context_.reset();
      return false;
    }
    timings_.add("gl_context", msSince(t));
    ++timings_.gl_contexts;
    timings_.backend = context_->backend();
    if (announce) announceContext();
    return true;
  }
  void announceContext() const {
    if (o_.verbosity >= 2) std::cerr << "gltf-preview: " << context_->description() << "\n";
  }

  // Loads `input`, and makes the GL context at the same time when this process has none yet
  // (the first GL file, outside a sandboxed worker, which makes its context before it reads
  // the file): the load runs on another thread (it is CPU-only, touches no GL and no member
  // but the --env cache, which nothing else uses meanwhile) while this one makes the context.
  // Messages and exit codes are those of the load and then the context, as one after the
  // other. `*context_err` is empty, or why the context could not be made.
  // `*load_ms`: the load's own time.
  bool loadWithContext(const std::string& input, const LoadOptions& lo, Scene* scene, LoadError* le,
                       std::string* context_err, double* load_ms) {
    auto load = [&] {
      const auto t = Clock::now();
      const bool ok = loadScene(input, lo, scene, le);
      *load_ms = msSince(t);
      return ok;
    };
    if (context_ || o_.renderer == "cpu") return load();
    std::future<bool> loading;
    try {
      loading = std::async(std::launch::async, load);
    } catch (const std::system_error&) {
      return load();  // no thread: one after the other
    }
    std::string err;
    const bool made = ensureContext(&err, false);
    const bool loaded = loading.get();
    if (!made) *context_err = err.empty() ? "cannot make a GL context" : err;
    return loaded;
  }

  // --timeout, thumbnail and --sandbox on: each input in a fresh worker process, so that a
  // stuck or crashing render costs only its own file; this process never makes a GL context.
  bool supervised() const { return o_.timeout_s > 0.0 || o_.sandbox == "on"; }

  // Before the first worker: what the kernel offers the sandbox. --sandbox on refuses to go
  // on without all of it (exit 3); auto says once what is missing and uses the rest.
  bool prepareSandbox(const std::string& first_input) {
    if (o_.sandbox == "off") return true;
    sandbox_ = probeSandbox();
    if (o_.camera == "all" && sandbox_.landlock_abi > 0) {
      // Landlock names each file a worker may write before the scene is read.
      if (o_.sandbox == "on") {
        std::cerr << first_input << ": --sandbox on: --camera all writes a file per camera, which the sandbox "
                                    "cannot name before the scene is read (use --sandbox auto or off)\n";
        return false;
      }
      sandbox_.landlock_abi = 0;
      sandbox_.landlock_reason = "--camera all names its outputs after the scene is read";
    }
    if (sandbox_.complete()) return true;
    if (o_.sandbox == "on") {
      std::cerr << first_input << ": --sandbox on: " << sandbox_.missing() << "\n";
      return false;
    }
    if (o_.verbosity >= 1)
      std::cerr << "warning: the sandbox is incomplete here: " << sandbox_.missing()
                << "; workers run with what is left (--sandbox off to silence)\n";
    return true;
  }

  // The files a worker for `input` writes: its output, and on a --reference mismatch the
  // actual and difference images, each through its temporary file (atomic_write.h), which
  // this process renames into place after the worker (Landlock lets the worker write the
  // temporary files it names, not rename them).
  std::vector<AtomicTarget> workerTargets(const std::string& input) const {
    if (o_.camera == "all") return {};
    const std::string out = outputPath(input);
    std::vector<AtomicTarget> files = {atomicTarget(out, owner_pid_)};
    if (!o_.reference.empty()) {
      files.push_back(atomicTarget(stemPath(out) + ".actual.png", owner_pid_));
      files.push_back(atomicTarget(stemPath(out) + ".diff.png", owner_pid_));
    }
    return files;
  }
  std::vector<std::string> workerOutputs(const std::string& input) const {
    std::vector<std::string> files;
    for (const AtomicTarget& t : workerTargets(input)) files.push_back(t.write);
    return files;
  }

  // In the worker, before the glTF file is opened (viewer/app/cli/sandbox.h): Landlock's start
  // stage while the worker has one thread, the GL context (Mesa reads its driver files and
  // starts its threads), then the worker's own Landlock stage and the seccomp filter.
  int enterSandbox(const std::string& input) {
    SandboxPlan plan;
    std::error_code ec;
    const fs::path in = fs::absolute(input, ec);
    plan.read = {in.string(), fs::weakly_canonical(in, ec).parent_path().string()};
    if (!o_.env.empty() && o_.env != "none") plan.read.push_back(o_.env);
    if (!o_.reference.empty()) plan.read.push_back(o_.reference);
    if (!o_.no_cache && (o_.roughness || renderSettings(o_).shading != Shading::Worksheet))
      plan.read.push_back(defaultCacheDir());
    for (const std::string& p : sandboxSystemReadPaths()) plan.read.push_back(p);
    plan.write = workerOutputs(input);
    plan.input = input;
    // --sandbox off: sandbox_ offers nothing, and nothing is applied.
    std::string err;
    auto t = Clock::now();
    if (sandbox_.landlock_abi > 0 && !applyStartSandbox(sandboxStartPlan(plan), sandbox_, &err)) {
      std::cerr << input << ": cannot enter the sandbox: " << err << "\n";
      return kGl;
    }
    double ms = msSince(t);
    if (o_.sandbox != "off" && o_.renderer != "cpu" && !ensureContext(&err)) {
      std::cerr << input << ": " << err << "\n";
      return kGl;
    }
    t = Clock::now();
    if (!applySandbox(plan, sandbox_, supervisorReportFd(), &err)) {
      std::cerr << input << ": cannot enter the sandbox: " << err << "\n";
      return kGl;
    }
    timings_.add("sandbox", ms + msSince(t));
    return kOk;
  }

  int renderSupervised(const std::string& input) {
    // The worker writes temporary files named after this process, which renames them.
    owner_pid_ = int(getpid());
    const std::vector<AtomicTarget> targets = workerTargets(input);
    // Direct outputs (a device) the worker creates before its sandbox and leaves empty are
    // removed after it.
    std::vector<std::string> created;
    for (const AtomicTarget& t : targets) {
      std::error_code ec;
      if (t.direct() && !fs::exists(fs::symlink_status(t.write, ec))) created.push_back(t.write);
    }
    std::string message;
    int code = runSupervised(
        [&] {
          defer_commit_ = !targets.empty();
#ifdef GP_TEST_HOOKS
          stallOrCrash(input);
#endif
          const auto start = Clock::now();
          int c = enterSandbox(input);
          if (c == kOk) c = renderOne(input);
          timings_.process = "worker";
          timings_.add("total", msSince(start));
          if (o_.timings) std::cerr << timings_.json() << "\n";
          return c;
        },
        o_.timeout_s, &message);
    if (!message.empty()) std::cerr << input << ": " << message << "\n";
    // A worker that ended by itself left complete temporary files or empty ones (those it
    // did not write, or truncated after a failed write); one that was killed or broke its
    // sandbox may have left a partial one: removed, the old output stays.
    for (const AtomicTarget& t : targets) {
      if (t.direct()) continue;
      std::error_code ec;
      const bool written = fs::is_regular_file(fs::symlink_status(t.write, ec)) && fs::file_size(t.write, ec) > 0 && !ec;
      std::string err;
      if (message.empty() && written) {
        if (!commitAtomic(t, &err)) {
          std::cerr << input << ": " << err << "\n";
          code = worse(code, kWrite);
        }
      } else {
        abandonAtomic(t);
      }
    }
    for (const std::string& f : created) {
      std::error_code ec;
      if (fs::is_regular_file(fs::symlink_status(f, ec)) && fs::file_size(f, ec) == 0 && !ec) fs::remove(f, ec);
    }
    return code;
  }

  int renderOne(const std::string& input) {
    const RenderSettings rs = renderSettings(o_);
    LoadOptions lo = loadOptions(o_, LoadPurpose::Render);
    lo.env_cache = &env_cache_;
    Scene scene;
    LoadError le;
    std::string context_err;
    const bool had_context = context_ != nullptr;
    double load_ms = 0.0;
    const bool loaded = loadWithContext(input, lo, &scene, &le, &context_err, &load_ms);
    // The loader times its image decoding; parse is the rest of the load (a context made
    // meanwhile is gl_context's).
    timings_.add("parse", load_ms - scene.decode_ms);
    timings_.add("image_decode", scene.decode_ms);
    timings_.images_decoded += scene.decoded_images;
    if (!loaded) {
      std::cerr << le.message << "\n";
      return exitCodeOf(le.status);
    }
    if (o_.verbosity >= 1)
      for (const auto& w : scene.warnings) std::cerr << "warning: " << input << ": " << w << "\n";
    if (o_.verbosity >= 2)
      for (size_t i = 0; i < scene.images.size(); ++i)
        if (scene.images[i].level > 0)
          std::cerr << "gltf-preview: images[" << i << "]: decoded at " << scene.images[i].width << "x"
                    << scene.images[i].height << ", level " << scene.images[i].level << " of "
                    << scene.image_sizes[i].first << "x" << scene.image_sizes[i].second << "\n";
    if (o_.verbosity >= 2 && scene.env_kind == EnvKind::Cube && scene.environment)
      std::cerr << "gltf-preview: environment " << scene.environment->source << ": cube faces "
                << scene.environment->faces[0].width << "x" << scene.environment->faces[0].height << "\n";
    // The CPU reference never creates a GL context.
    if (o_.renderer == "cpu") return renderCpu(input, scene);
    prepare(input, &scene, rs);
    std::string err;
    if (!context_err.empty()) {
      std::cerr << input << ": " << context_err << "\n";
      return kGl;
    }
    if (!had_context && context_) announceContext();
    if (!ensureContext(&err)) {
      std::cerr << input << ": " << err << "\n";
      return kGl;
    }
    auto t = Clock::now();
    // One scene, one set of settings: no image is uploaded twice.
    renderer_.freeImagesOnUpload(&scene);
    if (!renderer_.setScene(scene, rs, &err)) {
      std::cerr << input << ": " << err << "\n";
      return kGl;
    }
    // setScene compiles the shader variants it needs; upload is the rest.
    timings_.add("upload", msSince(t) - renderer_.shaderCompileMs());
    timings_.add("shader_compile", renderer_.shaderCompileMs());
    timings_.shader_variants = renderer_.compiledVariants();
    timings_.environment_uploads = renderer_.environmentUploads();
    timings_.environment_decodes = env_cache_.decodes();
    std::vector<NamedPose> poses;
    if (int c = cameraPoses(scene, input, &poses); c != kOk) return c;
    int code = kOk;
    for (const auto& np : poses) code = worse(code, renderCamera(input, np, cameraOutputPath(input, np)));
    return code;
  }

  // The cameras --camera picks from the scene, or exit 2 with the reason.
  int cameraPoses(const Scene& scene, const std::string& input, std::vector<NamedPose>* poses) {
    std::string err;
    if (selectCameras(scene, o_.camera, double(o_.width) / double(o_.height), poses, &err)) return kOk;
    std::cerr << input << ": " << err << "\n";
    return kInput;
  }

  // One camera's output: --camera all adds .cam{N} before the extension.
  std::string cameraOutputPath(const std::string& input, const NamedPose& np) const {
    const std::string out = outputPath(input);
    return o_.camera == "all" ? withSuffix(out, ".cam" + std::to_string(std::max(np.index, 0))) : out;
  }

  // What the variants read of the environment (the plan's environmentNeeds): the prefiltered
  // levels (the light's own mips, the cache, or a GGX prefilter computed here), the irradiance
  // coefficients and the BRDF table, all in prepareEnvironment (environment_prep.h).
  void prepare(const std::string& input, Scene* scene, const RenderSettings& rs) {
    if (o_.roughness && scene->env_kind == EnvKind::BuiltIn && o_.verbosity >= 1)
      std::cerr << "warning: " << input << ": --roughness needs a cube environment; the built-in sky stays a mirror\n";
    PrepareOptions po;
    if (!o_.no_cache) po.cache_dir = defaultCacheDir();
    // A shared --env keeps its levels and coefficients for the next file of the batch.
    po.env_cache = &env_cache_;
    PrepareInfo info;
    prepareEnvironment(scene, rs, po, &info);
    // One key for the whole preparation of the light (prefilter, irradiance, BRDF table).
    if (info.needs.prefiltered || info.needs.irradiance_sh || info.needs.brdf_table)
      timings_.add("prefilter", info.prefilter_ms + info.irradiance_ms + info.brdf_ms);
    if (o_.verbosity < 2) return;
    const PrefilterInfo& pi = info.prefilter;
    if (info.prefiltered && info.builtin_embedded)
      std::cerr << "gltf-preview: prefiltered environment: the built-in sky's, embedded in the binary\n";
    else if (info.prefiltered)
      std::cerr << "gltf-preview: prefiltered environment: "
                << (info.builtin_baked ? std::string("the built-in sky baked into 128-pixel faces, ") : std::string())
                << (pi.from_cache ? "read from " + pi.cache_file
                    : pi.computed ? (pi.cache_file.empty() ? std::string("computed, not cached")
                                                           : "computed, cached in " + pi.cache_file)
                                  : std::string("the light's own mips"))
                << "\n";
    if (*info.irradiance) {
      const std::string how = info.irradiance;
      std::cerr << "gltf-preview: irradiance coefficients: "
                << (how == "light"                       ? std::string("the light's irradianceCoefficients")
                    : how == "embedded"                  ? std::string("the built-in sky's, embedded in the binary")
                    : how == "cache"                     ? "read from " + info.irradiance_cache_file
                    : info.irradiance_cache_file.empty() ? std::string("projected from the faces, not cached")
                                                         : "projected from the faces, cached in " + info.irradiance_cache_file)
                << "\n";
    }
    if (info.needs.brdf_table) {
      const std::string how = info.brdf_source;
      std::cerr << "gltf-preview: BRDF table " << kBrdfTableSize << "x" << kBrdfTableSize << ", " << kBrdfTableSamples
                << " samples: "
                << (how == "embedded" ? "embedded in the binary" : how == "cache" ? "read from the cache" : "computed")
                << "\n";
    }
  }

  std::string outputPath(const std::string& input) const {
    if (!o_.output.empty() && o_.out_dir.empty()) return o_.output;
    if (auto it = outputs_.find(input); it != outputs_.end()) return it->second;
    return (fs::path(o_.out_dir) / (fs::path(input).stem().string() + ".png")).string();
  }

  // A batch writes DIR/{stem}.png; where two inputs share a stem (Model/glTF/Model.gltf and
  // Model/glTF-Binary/Model.glb), the later one in input order writes {stem}-2.png (-3 ...,
  // never a name another input takes), with a warning, instead of overwriting the first.
  void assignOutputs(const std::vector<std::string>& inputs) {
    std::map<std::string, std::string> taken;  // output file name -> input that writes it
    for (const std::string& in : inputs) taken.emplace(fs::path(in).stem().string() + ".png", in);
    for (const std::string& in : inputs) {
      if (outputs_.count(in)) continue;  // the same file listed twice writes one picture
      const std::string stem = fs::path(in).stem().string();
      std::string name = stem + ".png";
      if (taken[name] != in) {
        for (int n = 2;; ++n) {
          name = stem + "-" + std::to_string(n) + ".png";
          if (taken.emplace(name, in).second) break;
        }
        if (o_.verbosity >= 1)
          std::cerr << "warning: " << in << ": " << taken[stem + ".png"] << " writes " << stem
                    << ".png too; this one writes " << name << "\n";
      }
      outputs_[in] = (fs::path(o_.out_dir) / name).string();
    }
  }

  int renderCamera(const std::string& input, const NamedPose& np, const std::string& out) {
    // The sampling defaults (glSsaa, glMsaa) and the supersampled path are the window's too,
    // lowered to what this context allows.
    int ssaa = 0, msaa = 0;
    if (int c = sampling(input, &ssaa, &msaa); c != kOk) return c;
    std::string err;
    SupersampledTarget target;
    if (!target.create(o_.width, o_.height, ssaa, msaa, &err)) {
      std::cerr << input << ": " << err << "\n";
      return kGl;
    }
    auto t = Clock::now();
    target.draw(renderer_, np.pose);
    finishRendering();
    timings_.add("render", msSince(t));
    t = Clock::now();
    std::vector<uint8_t> px = target.read();
    timings_.add("readback", msSince(t));
    if (const unsigned e = takeRenderError(); e != 0) {
      std::cerr << input << ": GL error " << e << " while rendering " << np.label << "\n";
      return kGl;
    }
    return writeOutput(input, out, std::move(px));
  }

  // The supersampling factor and sample count of this render: --ssaa / --msaa (defaults 2 and
  // 0), lowered to what the context allows (GL_MAX_RENDERBUFFER_SIZE, GL_MAX_TEXTURE_SIZE and
  // GL_MAX_VIEWPORT_DIMS for width x ssaa and height x ssaa, GL_MAX_SAMPLES for msaa) with
  // one warning line naming what is used. Exit 1 when even one sample per pixel does not fit.
  int sampling(const std::string& input, int* ssaa, int* msaa) {
    const int want_ssaa = glSsaa(o_);
    const int want_msaa = glMsaa(o_);
    const ContextLimits lim = contextLimits();
    const int samples = lim.samples;
    const int max_w = std::min({lim.renderbuffer_size, lim.texture_size, lim.viewport_width});
    const int max_h = std::min({lim.renderbuffer_size, lim.texture_size, lim.viewport_height});
    if (o_.width > max_w || o_.height > max_h) {
      std::cerr << "gltf-preview: " << input << ": --size " << o_.width << "x" << o_.height
                << " is over this context's largest render of " << max_w << "x" << max_h
                << " pixels (see --help)\n";
      return kUsage;
    }
    *ssaa = std::max(1, std::min({want_ssaa, max_w / o_.width, max_h / o_.height}));
    *msaa = want_msaa > 1 ? std::min(want_msaa, std::max(samples, 1)) : want_msaa;
    if ((*ssaa != want_ssaa || *msaa != want_msaa) && !sampling_warned_ && o_.verbosity >= 1) {
      sampling_warned_ = true;
      std::cerr << "warning: " << input << ": this context renders at most " << max_w << "x" << max_h
                << " pixels with " << samples << " samples; using --ssaa " << *ssaa << " --msaa " << *msaa
                << " (asked for --ssaa " << want_ssaa << " --msaa " << want_msaa << ")\n";
    }
    return kOk;
  }

  // The CPU reference path of --renderer cpu: the same cameras, size, part and background.
  int renderCpu(const std::string& input, const Scene& scene) {
    std::string err;
    SphereFit sphere;
    // 1e-3 of the radius: float positions of a unit sphere are good to ~1e-7.
    if (!fitSphere(scene, 1e-3, &sphere, &err)) {
      std::cerr << err << "\n";
      return kUnsupported;
    }
    // The settings of the GL path; what the reference does not model (--roughness) was
    // refused before (cpuUnsupportedOption).
    const RenderSettings rs = renderSettings(o_);
    std::vector<NamedPose> poses;
    if (int c = cameraPoses(scene, input, &poses); c != kOk) return c;
    int code = kOk;
    for (const auto& np : poses) {
      const std::string out = cameraOutputPath(input, np);
      const auto t = Clock::now();
      ReferenceImage ref;
      if (!renderReference(scene, sphere, rs, np.pose, o_.width, o_.height, o_.ssaa > 0 ? o_.ssaa : 4,
                           &ref, &err)) {
        std::cerr << err << "\n";
        code = worse(code, kUnsupported);
        continue;
      }
      timings_.add("render", msSince(t));
      code = worse(code, writeOutput(input, out, std::move(ref.rgba)));
    }
    return code;
  }

  // Writes RGBA8 pixels (top row first) to `out` and checks them against --reference.
  int writeOutput(const std::string& input, const std::string& out, std::vector<uint8_t> px) {
    std::string err;
    auto t = Clock::now();
    std::error_code ec;
    const fs::path parent = fs::path(out).parent_path();
    if (!parent.empty()) fs::create_directories(parent, ec);
    int channels = 4;
    if (isJpeg(out)) {
      for (size_t i = 0, j = 0; i < px.size(); i += 4, j += 3)
        for (int c = 0; c < 3; ++c) px[j + size_t(c)] = px[i + size_t(c)];
      channels = 3;
    }
    // The image goes to a temporary file beside `out` and is renamed into place: here, or
    // by the supervisor after a sandboxed worker (defer_commit_).
    const AtomicTarget target = atomicTarget(out, owner_pid_);
#ifdef GP_TEST_HOOKS
    killDuringEncode(input);
#endif
    if (!writeImage(target.write, o_.width, o_.height, channels, px.data(), &err)) {
      discard(target);
      std::cerr << input << ": " << named(err, target, out) << "\n";
      return kWrite;
    }
    timings_.add("encode", msSince(t));
    int code = kOk;
    if (!o_.reference.empty()) code = compareWithReference(input, out, target.write);
    if (!defer_commit_ && !commitAtomic(target, &err)) {
      std::cerr << input << ": " << err << "\n";
      return kWrite;
    }
    return code;
  }

  // An error message about a temporary file names the output instead.
  static std::string named(std::string err, const AtomicTarget& t, const std::string& out) {
    for (size_t at; !t.direct() && (at = err.find(t.write)) != std::string::npos;) err.replace(at, t.write.size(), out);
    return err;
  }

  // A failed write: the temporary file is removed, or, in a sandboxed worker, which may not
  // remove files, emptied for the supervisor to remove.
  void discard(const AtomicTarget& t) const {
    if (t.direct()) return;
    if (!defer_commit_) {
      abandonAtomic(t);
    } else if (truncate(t.write.c_str(), 0) != 0) {
      // Nothing more to do: the supervisor removes what it did not get complete.
    }
  }

#ifdef GP_TEST_HOOKS
  // Test build only (tests/scale/): GP_TEST_KILL_IN_ENCODE=BYTES lets the encoder write
  // BYTES of the image, then ends the process with SIGKILL in the middle of its next write
  // (RLIMIT_FSIZE raises SIGXFSZ there), for inputs containing GP_TEST_MATCH when it is set.
  static void onFileSizeExceeded(int) { kill(getpid(), SIGKILL); }
  // Test build only (tests/hostile/, tests/sandbox/): in a worker, GP_TEST_STALL_MS sleeps
  // that many milliseconds before the work and GP_TEST_CRASH raises SIGABRT (not SIGSEGV:
  // AddressSanitizer turns a SEGV into its own report), for inputs containing GP_TEST_MATCH
  // when it is set.
  static void stallOrCrash(const std::string& input) {
    const char* match = std::getenv("GP_TEST_MATCH");
    if (match && *match && input.find(match) == std::string::npos) return;
    if (const char* v = std::getenv("GP_TEST_STALL_MS")) {
      char* end = nullptr;
      const long ms = std::strtol(v, &end, 10);
      if (*v && *end == '\0' && ms > 0 && ms < 3600 * 1000) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    }
    if (std::getenv("GP_TEST_CRASH")) raise(SIGABRT);
  }
  static void killDuringEncode(const std::string& input) {
    const char* bytes = std::getenv("GP_TEST_KILL_IN_ENCODE");
    const char* match = std::getenv("GP_TEST_MATCH");
    if (!bytes || (match && *match && input.find(match) == std::string::npos)) return;
    signal(SIGXFSZ, onFileSizeExceeded);
    const rlim_t n = rlim_t(std::strtoul(bytes, nullptr, 10));
    const rlimit lim = {n, n};
    setrlimit(RLIMIT_FSIZE, &lim);
  }
#endif

  // Compares the image written to `written` (out's temporary file) with --reference; on a
  // mismatch writes {out}.actual.png and {out}.diff.png, each through its temporary file.
  int compareWithReference(const std::string& input, const std::string& out, const std::string& written) {
    CompareStats st;
    std::string err;
    const std::string diff = stemPath(out) + ".diff.png";
    // A reference of another size is a mismatch (exit 4); one that cannot be read is left to
    // the comparison, which names what is wrong with it (exit 2).
    std::ifstream ref_file(o_.reference, std::ios::binary);
    const std::vector<uint8_t> ref_bytes((std::istreambuf_iterator<char>(ref_file)), std::istreambuf_iterator<char>());
    ImageProbe probe;
    std::string probe_err;
    if (ref_file.is_open() && probeImage(ref_bytes, o_.reference, &probe, &probe_err) &&
        (probe.width != o_.width || probe.height != o_.height)) {
      std::fprintf(stderr, "%s: the render's size %dx%d differs from %s (%dx%d)\n", input.c_str(), o_.width,
                   o_.height, o_.reference.c_str(), probe.width, probe.height);
      return kMismatch;
    }
    if (!compareImageFiles(written, o_.reference, failThreshold(o_.tolerance_level), "", &st, &err)) {
      std::cerr << input << ": " << err << "\n";
      return kInput;
    }
    if (st.failing_percent <= o_.tolerance_percent) return kOk;
    const std::string actual = stemPath(out) + ".actual.png";
    const AtomicTarget actual_t = atomicTarget(actual, owner_pid_), diff_t = atomicTarget(diff, owner_pid_);
    std::error_code ec;
    // Landlock named the temporary files: copied into, not replaced.
    {
      std::ifstream from(written, std::ios::binary);
      std::ofstream to(actual_t.write, std::ios::binary | std::ios::trunc);
      to << from.rdbuf();
    }
    compareImageFiles(written, o_.reference, failThreshold(o_.tolerance_level), diff_t.write, &st, &err);
    if (!defer_commit_) {
      if (!commitAtomic(actual_t, &err) || !commitAtomic(diff_t, &err)) std::cerr << input << ": " << err << "\n";
    }
    std::fprintf(stderr,
                 "%s: image differs from %s: %.3f %% of pixels over %g/255 (allowed %g %%), max "
                 "error %.1f/255; actual %s, difference %s\n",
                 input.c_str(), o_.reference.c_str(), st.failing_percent, o_.tolerance_level,
                 o_.tolerance_percent, st.max_error * 255.0, actual.c_str(), diff.c_str());
    return kMismatch;
  }

  const Options& o_;
  std::unique_ptr<HeadlessContext> context_;
  Renderer renderer_;
  Timings timings_;
  SandboxSupport sandbox_;  // what the kernel offers each worker's sandbox
  std::map<std::string, std::string> outputs_;  // a batch's output path of each input
  bool sampling_warned_ = false;  // the lowered --ssaa / --msaa warning is given once
  int owner_pid_ = 0;  // the process that renames temporary outputs (0: the writer)
  bool defer_commit_ = false;  // in a sandboxed worker: the supervisor renames them
  Manifest manifest_;  // --skip-unchanged: what the output folder's manifests say
  EnvironmentCache env_cache_;  // the --env environments this process decoded
  std::string options_hash_;  // --skip-unchanged: pixelOptionsHash of this run
};

int compareCommand(const Options& o) {
  if (o.inputs.size() != 2) {
    std::cerr << "gltf-preview: compare needs A.png B.png (see --help)\n";
    return kUsage;
  }
  MaskSpec spec;
  if (!o.mask.empty() && !parseMaskSpec(o.mask, &spec)) {
    std::cerr << "gltf-preview: --mask " << o.mask << ": expected sphere, background or band:N\n";
    return kUsage;
  }
  Image a, b;
  std::string err;
  for (int i = 0; i < 2; ++i)
    if (!readImageFile(o.inputs[size_t(i)], i == 0 ? &a : &b, &err)) {
      std::cerr << err << "\n";
      return kInput;
    }
  if (a.width != b.width || a.height != b.height) {
    // Images of two sizes do not match: a mismatch (exit 4), not an input error.
    std::fprintf(stderr, "%s: size %dx%d differs from %s (%dx%d)\n", o.inputs[0].c_str(), a.width, a.height,
                 o.inputs[1].c_str(), b.width, b.height);
    return kMismatch;
  }
  std::vector<uint8_t> mask;
  if (spec.kind != MaskKind::None) {
    // The coverage comes from a --background none render: A's alpha, else B's.
    std::vector<uint8_t> coverage = coverageFromAlpha(a);
    auto opaque = [](const std::vector<uint8_t>& c) {
      return std::all_of(c.begin(), c.end(), [](uint8_t v) { return v == 255; });
    };
    if (opaque(coverage)) coverage = coverageFromAlpha(b);
    if (opaque(coverage)) {
      std::cerr << o.inputs[0] << ": --mask needs coverage: A or B must have transparent pixels "
                                  "(a --background none render)\n";
      return kInput;
    }
    mask = makeMask(coverage, a.width, a.height, spec);
  }
  Metrics m;
  if (!computeMetrics(a, b, mask, failThreshold(o.tolerance_level), &m, &err)) {
    std::cerr << o.inputs[0] << ": " << err << " (" << o.inputs[1] << ")\n";
    return kInput;
  }
  const bool pass = m.over_percent <= o.tolerance_percent;
  // JSON has no infinity: identical images give "psnr": null.
  char psnr[32] = "null";
  if (std::isfinite(m.psnr)) std::snprintf(psnr, sizeof psnr, "%.6g", m.psnr);
  std::printf(
      "{\"a\": \"%s\", \"b\": \"%s\", \"width\": %d, \"height\": %d, \"mask\": \"%s\", "
      "\"counted_pixels\": %lld, \"rmse\": %.6g, \"psnr\": %s, \"max_error\": %.6g, "
      "\"over_threshold_pixels\": %lld, \"over_threshold_percent\": %.6g, \"ssim\": %.6g, "
      "\"threshold\": %g, \"pass\": %s}\n",
      o.inputs[0].c_str(), o.inputs[1].c_str(), m.width, m.height, o.mask.empty() ? "all" : o.mask.c_str(),
      (long long)m.counted_pixels, m.rmse, psnr, m.max_error, (long long)m.over_pixels, m.over_percent,
      m.ssim, o.tolerance_level, pass ? "true" : "false");
  return pass ? kOk : kMismatch;
}

int viewCommand(const char* argv0, int argc, char** argv) {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) self = fs::absolute(argv0, ec);
  const std::string viewer = (self.parent_path() / "gltf-preview-view").string();
  std::vector<char*> args;
  args.push_back(const_cast<char*>(viewer.c_str()));
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(viewer.c_str(), args.data());
  std::cerr << "gltf-preview: cannot run " << viewer << " (" << std::strerror(errno) << ")\n";
  return kGl;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "gltf-preview: a command is needed (see --help)\n";
    return kUsage;
  }
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help") {
    std::cout << kHelp;
    return kOk;
  }
  if (cmd == "--version") {
    std::cout << "gltf-preview " << GP_VERSION << "\n";
    return kOk;
  }
  // The window is another program: it starts with the malloc tunables set instead.
  if (cmd == "view") {
    setRestartEnvironment();
    return viewCommand(argv[0], argc, argv);
  }
  // glibc's malloc tuned for large blocks (malloc_tunables.h): returns unless it restarts.
  restartWithMallocTunables(argv);
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& a : args)
    if (a == "-h" || a == "--help") {
      std::cout << kHelp;
      return kOk;
    }
  if (cmd == "report") return reportCommand(args);
  Options o;
  if (cmd == "thumbnail") {
    // The freedesktop thumbnailer form: thumbnail -s SIZE INPUT OUTPUT.
    o.camera = "auto";
    o.background = Background{BackgroundMode::Transparent, glm::vec3(0.0f)};
  }
  if (cmd != "render" && cmd != "thumbnail" && cmd != "compare" && cmd != "info") {
    std::cerr << "gltf-preview: unknown command '" << cmd << "' (see --help)\n";
    return kUsage;
  }
  const std::string e = parseOptions(args, &o, false);
  if (!e.empty()) {
    std::cerr << "gltf-preview: " << e << " (see --help)\n";
    return kUsage;
  }
  if (cmd != "render" && (o.shard.active() || o.skip_unchanged)) {
    std::cerr << "gltf-preview: " << (o.shard.active() ? "--shard" : "--skip-unchanged") << " is for render, not "
              << cmd << " (see --help)\n";
    return kUsage;
  }
  // --spp is the CPU reference's environment samples per ray: the GL path has no use for it.
  if (!refusedOption(o, {"--spp"}).empty() && (cmd == "compare" || cmd == "info" || o.renderer != "cpu")) {
    std::cerr << "gltf-preview: --spp is an option of --renderer cpu (environment samples per ray), not of "
              << (cmd == "compare" || cmd == "info" ? cmd : std::string("the GL renderer")) << " (see --help)\n";
    return kUsage;
  }
  if (cmd == "compare") return compareCommand(o);
  if (cmd == "info") return infoCommand(o);
  if (cmd == "thumbnail") {
    if (o.inputs.size() != 2) {
      std::cerr << "gltf-preview: thumbnail needs -s SIZE INPUT OUTPUT\n";
      return kUsage;
    }
    if (const std::string r = refusedOption(o, {"-o", "--output", "--out-dir"}); !r.empty()) {
      std::cerr << "gltf-preview: thumbnail writes its OUTPUT argument (" << r << " is for render; see --help)\n";
      return kUsage;
    }
    o.output = o.inputs[1];
    o.inputs.pop_back();
    // The desktop runs thumbnailers unattended: always a sandboxed worker with a deadline.
    if (!o.sandbox.empty()) {
      std::cerr << "gltf-preview: thumbnail always sandboxes where the kernel can (--sandbox is for render)\n";
      return kUsage;
    }
    if (o.timeout_s <= 0.0) o.timeout_s = kThumbnailTimeoutS;
    // Supersampling 4x4 suits small pictures; large ones are capped at a 2048-pixel render.
    if (o.ssaa < 0) o.ssaa = std::clamp(2048 / std::max(o.width, o.height), 1, 4);
  }
  if (!o.mask.empty()) {
    std::cerr << "gltf-preview: --mask is an option of compare, not of " << cmd << " (see --help)\n";
    return kUsage;
  }
  // What the CPU reference does not model is refused by name (cli.md), never ignored.
  if (const std::string why = cpuUnsupportedOption(o); !why.empty()) {
    std::cerr << (o.inputs.empty() ? std::string("gltf-preview") : o.inputs.front()) << ": " << why << "\n";
    return kUnsupported;
  }
  // Mesa's shader cache in a folder it can write, and the sandbox lets it (shader_cache.h).
  if (o.renderer != "cpu") prepareShaderCache();
  Headless headless(o);
  const int code = headless.run();
  // Every output is written and renamed, and the report and --timings are out: the process
  // ends here, without tearing down the GL context, llvmpipe's threads and LLVM's static
  // objects, which the kernel frees anyway (about 6 ms of a 0.18 s render:
  // docs/performance.md). A sanitized build ends through exit(), for LeakSanitizer.
  if (!sanitizedBuild()) {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}
