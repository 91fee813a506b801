// Command-line options shared by gltf-preview and gltf-preview-view (cli.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "loader.h"
#include "plan/settings.h"
#include "shard.h"

namespace gp {

struct Options {
  std::vector<std::string> inputs;
  std::string output;  // -o FILE
  std::string out_dir;  // --out-dir DIR
  int width = 512, height = 512;
  int scene = -1;
  std::string camera;  // "" = default, "auto", "all", or an index
  int part = 4;
  std::string env;  // "" = the scene's, "none", or a folder
  std::optional<Background> background;  // unset: Part 1 #000000, Parts 2-4 env
  TangentFrameRequest tangent_frame = TangentFrameRequest::Auto;
  int msaa = -1;  // -1 = default
  int ssaa = -1;
  std::string reference;
  double tolerance_level = 5.0;  // in 8-bit levels
  double tolerance_percent = 0.1;  // share of pixels allowed over it
  bool timings = false;
  // Safety (docs/limits.md): --limit raises the loader's caps; --timeout bounds each
  // render, run in a supervised worker process (viewer/app/cli/supervisor.h); 0 = none.
  LoadLimits limits;
  double timeout_s = 0.0;
  // --sandbox auto|on|off: Landlock + seccomp in each worker (viewer/app/cli/sandbox.h); "" = not
  // given (auto). `on` also parses every file in a worker when there is no --timeout.
  std::string sandbox;
  std::string backend = "auto";  // headless context: auto, osmesa or egl
  int jobs = 1;  // -j N: worker processes for a batch
  std::string report;  // --report FILE: per-file JSON report
  Shard shard;  // --shard K/N: this batch task's share (docs/scale.md)
  bool skip_unchanged = false;  // --skip-unchanged: the output folder's manifest
  std::string renderer = "gl";  // --renderer gl|cpu: the GL path or the CPU reference
  std::string mask;  // compare --mask sphere|background|band:N ("" = all pixels)
  // Environments and HDR (docs/environments.md).
  int env_size = 0;  // --env-size N: cube face size of a panorama; 0 = width / 4
  double env_rotate = 0.0;  // --env-rotate DEG: about +Y, counter-clockwise from above
  double exposure = 0.0;  // --exposure EV
  ToneMap tone_map = ToneMap::None;  // --tonemap none|clamp|neutral
  bool roughness = false;  // --roughness: rough metals read a prefiltered environment
  bool no_cache = false;  // --no-cache: no prefilter cache on disk
  Shading shading = Shading::Auto;  // --shading auto|worksheet|pbr (an explicit --part: worksheet)
  int spp = 0;  // --spp N: CPU reference environment samples per ray; 0 = default
  int verbosity = 1;  // 0 = -q, 1 = warnings, 2 = -v
  // view only
  std::string screenshot;
  int frames = 0;
  // Every option given on the command line, as written ("--exposure", "-o"), in order: what a
  // front end does not honour it refuses by name (refusedOption).
  std::vector<std::string> given;
};

// Parses the options after the command word. `allow_inputs` bounds how many positional
// arguments are taken. Returns "" on success, else the usage error (exit 1).
std::string parseOptions(const std::vector<std::string>& args, Options* options, bool view);

// The first option of `options.given` that is in `refused`, or "" when none is: a front end
// names what it does not honour instead of ignoring it.
std::string refusedOption(const Options& options, const std::vector<std::string>& refused);

// `render --renderer cpu` (and thumbnail): "" when the CPU reference models every option
// given, else one sentence naming the first option it does not (exit 5, cli.md).
std::string cpuUnsupportedOption(const Options& options);

// The render settings of the parsed options: the one translation for every front end (render,
// thumbnail, the window, the CPU reference).
RenderSettings renderSettings(const Options& options);

// What a front end reads of a scene: the loader's side of the one translation.
enum class LoadPurpose {
  Render,  // render and thumbnail: what the chosen part and shading read (planLoad), and the
  // GL path no finer a level than its views can read (image_levels.h)
  Window,  // the window: what any part or shading reads, since a key can choose each
  Info,  // info: the headers only (the validation probes every image); nothing decoded
};

// The loader's options for `purpose`: --scene, --env, --env-size and --limit for every front
// end, the decode flags by purpose. A batch's environment cache is the caller's to add.
LoadOptions loadOptions(const Options& options, LoadPurpose purpose);

// Whether --part was given on the command line (an explicit part means the worksheet path).
bool partGiven(const Options& options);

// The background actually used for a part: --background, else the part's default.
Background resolvedBackground(const Options& options);

// The sampling of a GL picture (`render`, and the window at rest): --ssaa, else 2 x 2
// supersampling, and --msaa, else none (the defaults of docs/error-vs-time.md).
int glSsaa(const Options& options);
int glMsaa(const Options& options);

// The failing threshold of --tolerance in float: more than L + 0.5 levels out of 255, so
// that an exact step of L passes.
double failThreshold(double level);

}  // namespace gp
