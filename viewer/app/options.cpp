#include "options.h"

#include "image_levels.h"
#include "plan/environment_prep.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace gp {
namespace {

bool toInt(const std::string& s, int* v) {
  const char* b = s.data();
  const char* e = b + s.size();
  auto r = std::from_chars(b, e, *v);
  return r.ec == std::errc() && r.ptr == e;
}

bool toDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}

bool parseColor(const std::string& s, glm::vec3* c) {
  if (s.size() != 7 || s[0] != '#') return false;
  for (int i = 0; i < 3; ++i) {
    int v = 0;
    auto r = std::from_chars(s.data() + 1 + 2 * i, s.data() + 3 + 2 * i, v, 16);
    if (r.ec != std::errc() || r.ptr != s.data() + 3 + 2 * i) return false;
    (*c)[i] = float(v) / 255.0f;
  }
  return true;
}

// "file=MB,buffer=MB,pixels=N,decoded=MB", any subset, in any order.
std::string parseLimits(const std::string& spec, LoadLimits* limits) {
  size_t start = 0;
  while (start <= spec.size()) {
    size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    const std::string item = spec.substr(start, end - start);
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    uint64_t n = 0;
    const char* b = item.data() + (eq == std::string::npos ? item.size() : eq + 1);
    const char* e = item.data() + item.size();
    const auto r = std::from_chars(b, e, n);
    const bool number = eq != std::string::npos && b != e && r.ec == std::errc() && r.ptr == e && n > 0;
    // MB values stop at 1 TB, pixels at 2^40, so that the byte counts cannot overflow.
    if (number && key == "file" && n <= (1u << 20)) limits->file_bytes = n << 20;
    else if (number && key == "buffer" && n <= (1u << 20)) limits->buffer_bytes = n << 20;
    else if (number && key == "decoded" && n <= (1u << 20)) limits->decoded_bytes = n << 20;
    else if (number && key == "pixels" && n <= (uint64_t(1) << 40)) limits->pixels = n;
    else
      return "--limit " + item + ": expected file=MB, buffer=MB, decoded=MB or pixels=N with a positive whole number";
    start = end + 1;
  }
  return "";
}

}  // namespace

bool partGiven(const Options& o) { return !refusedOption(o, {"--part"}).empty(); }

double failThreshold(double level) { return (level + 0.5) / 255.0; }

// docs/error-vs-time.md: supersampling 2 x 2 cuts the error by 20-57 % for 0-33 % more
// end-to-end time at 512 px; multisampling does not reduce it measurably there.
int glSsaa(const Options& o) { return o.ssaa > 0 ? o.ssaa : 2; }
int glMsaa(const Options& o) { return o.msaa >= 0 ? o.msaa : 0; }

RenderSettings renderSettings(const Options& o) {
  RenderSettings rs;
  rs.part = o.part;
  rs.background = resolvedBackground(o);
  rs.tangent_frame = o.tangent_frame;
  rs.exposure = float(o.exposure);
  rs.tone_map = o.tone_map;
  rs.env_rotate_deg = o.env_rotate;
  rs.roughness = o.roughness;
  // An explicit --part N asks for the worksheet's part: the worksheet path (cli.md).
  rs.shading = o.shading == Shading::Auto && partGiven(o) ? Shading::Worksheet : o.shading;
  rs.spp = o.spp;
  return rs;
}

LoadOptions loadOptions(const Options& o, LoadPurpose purpose) {
  LoadOptions lo;
  lo.scene = o.scene;
  lo.env = o.env;
  lo.env_size = o.env_size;
  lo.limits = o.limits;
  switch (purpose) {
    case LoadPurpose::Render:
      planLoad(renderSettings(o), &lo);
      // The CPU reference samples level 0.
      if (o.renderer != "cpu") lo.image_levels = [o](const Scene& s) { return imageLevels(s, o); };
      break;
    case LoadPurpose::Window:
      lo.env_mips = o.roughness;
      lo.decode_normal_maps = true;
      lo.decode_base_color = true;
      lo.shading = Shading::Pbr;
      lo.part = 4;
      lo.decode_pbr_maps = true;
      break;
    case LoadPurpose::Info:
      lo.decode_normal_maps = false;
      lo.decode_base_color = false;
      lo.decode_pbr_maps = false;
      break;
  }
  return lo;
}

std::string refusedOption(const Options& o, const std::vector<std::string>& refused) {
  for (const std::string& g : o.given)
    for (const std::string& r : refused)
      if (g == r) return g;
  return "";
}

std::string cpuUnsupportedOption(const Options& o) {
  if (o.renderer != "cpu") return "";
  const std::string opt = refusedOption(o, {"--msaa", "--roughness", "--backend"});
  if (opt == "--msaa") return "--msaa: the CPU reference renderer (--renderer cpu) does not multisample; it averages --ssaa N x N rays per pixel";
  if (opt == "--roughness")
    return "--roughness: the CPU reference renderer (--renderer cpu) does not model rough metals (the GGX-prefiltered environment)";
  if (opt == "--backend") return "--backend: the CPU reference renderer (--renderer cpu) makes no GL context";
  return "";
}

Background resolvedBackground(const Options& o) {
  if (o.background) return *o.background;
  Background b;
  b.mode = o.part == 1 ? BackgroundMode::Color : BackgroundMode::Env;
  return b;
}

std::string parseOptions(const std::vector<std::string>& args, Options* o, bool view) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string* v) {
      if (i + 1 >= args.size()) return false;
      *v = args[++i];
      return true;
    };
    std::string v;
    if (!a.empty() && a[0] == '-' && a != "-") o->given.push_back(a);
    if (a == "-o" || a == "--output") {
      if (!value(&o->output)) return a + " needs a file name";
    } else if (a == "--out-dir") {
      if (!value(&o->out_dir)) return a + " needs a folder";
    } else if (a == "--size" || a == "-s") {
      if (!value(&v)) return a + " needs WxH or N";
      const auto x = v.find('x');
      int w = 0, h = 0;
      const bool ok = x == std::string::npos ? (toInt(v, &w) && (h = w, true))
                                             : toInt(v.substr(0, x), &w) && toInt(v.substr(x + 1), &h);
      if (!ok || w < 1 || h < 1 || w > 16384 || h > 16384)
        return "--size " + v + ": expected WxH or N, from 1 to 16384";
      o->width = w;
      o->height = h;
    } else if (a == "--scene") {
      if (!value(&v) || !toInt(v, &o->scene) || o->scene < 0) return "--scene needs an index >= 0";
    } else if (a == "--camera") {
      if (!value(&v)) return "--camera needs N, auto or all";
      int n = 0;
      if (v != "auto" && v != "all" && !(toInt(v, &n) && n >= 0))
        return "--camera " + v + ": expected N, auto or all";
      o->camera = v;
    } else if (a == "--part") {
      if (!value(&v) || !toInt(v, &o->part) || o->part < 1 || o->part > 4)
        return "--part needs 1, 2, 3 or 4";
    } else if (a == "--env") {
      if (!value(&o->env) || o->env.empty()) return "--env needs DIR, FILE or none";
    } else if (a == "--env-size") {
      if (!value(&v) || !toInt(v, &o->env_size) || o->env_size < 1 || o->env_size > 4096)
        return "--env-size needs a face size from 1 to 4096";
    } else if (a == "--env-rotate") {
      if (!value(&v) || !toDouble(v, &o->env_rotate)) return "--env-rotate needs DEGREES (a number)";
    } else if (a == "--exposure") {
      if (!value(&v) || !toDouble(v, &o->exposure) || std::abs(o->exposure) > 64)
        return "--exposure needs EV, a number from -64 to 64";
    } else if (a == "--tonemap") {
      if (!value(&v)) return "--tonemap needs none, clamp or neutral";
      if (v == "none") o->tone_map = ToneMap::None;
      else if (v == "clamp") o->tone_map = ToneMap::Clamp;
      else if (v == "neutral") o->tone_map = ToneMap::Neutral;
      else return "--tonemap " + v + ": expected none, clamp or neutral";
    } else if (a == "--roughness") {
      o->roughness = true;
    } else if (a == "--shading") {
      if (!value(&v)) return "--shading needs auto, worksheet or pbr";
      if (v == "auto") o->shading = Shading::Auto;
      else if (v == "worksheet") o->shading = Shading::Worksheet;
      else if (v == "pbr") o->shading = Shading::Pbr;
      else return "--shading " + v + ": expected auto, worksheet or pbr";
    } else if (a == "--spp") {
      if (!value(&v) || !toInt(v, &o->spp) || o->spp < 1 || o->spp > 1048576)
        return "--spp needs N, environment samples per ray from 1 to 1048576";
    } else if (a == "--no-cache") {
      o->no_cache = true;
    } else if (a == "--background") {
      if (!value(&v)) return "--background needs env, none or #rrggbb";
      Background b;
      if (v == "env") b.mode = BackgroundMode::Env;
      else if (v == "none") b.mode = BackgroundMode::Transparent;
      else if (parseColor(v, &b.color)) b.mode = BackgroundMode::Color;
      else return "--background " + v + ": expected env, none or #rrggbb";
      o->background = b;
    } else if (a == "--tangent-frame") {
      if (!value(&v)) return "--tangent-frame needs auto, worksheet, uv or gltf";
      if (v == "auto") o->tangent_frame = TangentFrameRequest::Auto;
      else if (v == "worksheet") o->tangent_frame = TangentFrameRequest::Worksheet;
      else if (v == "uv") o->tangent_frame = TangentFrameRequest::Uv;
      else if (v == "gltf") o->tangent_frame = TangentFrameRequest::Gltf;
      else return "--tangent-frame " + v + ": expected auto, worksheet, uv or gltf";
    } else if (a == "--msaa") {
      if (!value(&v) || !toInt(v, &o->msaa) || o->msaa < 0 || o->msaa > 64) return "--msaa needs 0..64";
    } else if (a == "--ssaa") {
      if (!value(&v) || !toInt(v, &o->ssaa) || o->ssaa < 1 || o->ssaa > 16) return "--ssaa needs 1..16";
    } else if (a == "--reference") {
      if (!value(&o->reference)) return "--reference needs a file";
    } else if (a == "--tolerance") {
      if (!value(&v)) return "--tolerance needs L,P";
      const auto c = v.find(',');
      if (c == std::string::npos || !toDouble(v.substr(0, c), &o->tolerance_level) ||
          !toDouble(v.substr(c + 1), &o->tolerance_percent) || o->tolerance_level < 0 ||
          o->tolerance_percent < 0 || o->tolerance_percent > 100)
        return "--tolerance " + v + ": expected L,P (levels out of 255, percent of pixels)";
    } else if (a == "-j" || a == "--jobs") {
      if (!value(&v) || !toInt(v, &o->jobs) || o->jobs < 1 || o->jobs > 64) return "-j needs 1..64";
    } else if (a == "--report") {
      if (!value(&o->report)) return "--report needs a file";
    } else if (view && (a == "--shard" || a == "--skip-unchanged")) {
      return a + " is for a render batch, not the window";
    } else if (a == "--shard") {
      if (!value(&v)) return "--shard needs K/N";
      if (const std::string e = parseShard(v, &o->shard); !e.empty()) return e;
    } else if (a == "--skip-unchanged") {
      o->skip_unchanged = true;
    } else if (a == "--backend") {
      if (!value(&o->backend) || (o->backend != "auto" && o->backend != "osmesa" && o->backend != "egl"))
        return "--backend needs auto, osmesa or egl";
    } else if (a == "--timings") {
      o->timings = true;
    } else if (a == "--limit") {
      if (!value(&v)) return "--limit needs file=MB,buffer=MB,pixels=N,decoded=MB";
      const std::string e = parseLimits(v, &o->limits);
      if (!e.empty()) return e;
    } else if (a == "--timeout") {
      if (!value(&v) || !toDouble(v, &o->timeout_s) || !(o->timeout_s > 0.0) || o->timeout_s > 86400.0)
        return "--timeout needs SECONDS, more than 0 and at most 86400";
    } else if (a == "--sandbox") {
      if (!value(&v) || (v != "auto" && v != "on" && v != "off")) return "--sandbox needs auto, on or off";
      o->sandbox = v;
    } else if (a == "--renderer") {
      if (!value(&v) || (v != "gl" && v != "cpu")) return "--renderer needs gl or cpu";
      o->renderer = v;
    } else if (a == "--mask") {
      if (!value(&v) || (v != "sphere" && v != "background" && v.rfind("band:", 0) != 0))
        return "--mask needs sphere, background or band:N";
      o->mask = v;
    } else if (a == "-q") {
      o->verbosity = 0;
    } else if (a == "-v") {
      o->verbosity = 2;
    } else if (view && a == "--screenshot") {
      if (!value(&o->screenshot)) return "--screenshot needs a file";
    } else if (view && a == "--frames") {
      if (!value(&v) || !toInt(v, &o->frames) || o->frames < 1) return "--frames needs N >= 1";
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      return "unknown option " + a;
    } else {
      o->inputs.push_back(a);
    }
  }
  // Parts 1 and 2 are unshaded (the environment by the normal): there is no material model
  // for pbr to change there.
  if (o->shading == Shading::Pbr && o->part < 3)
    return "--shading pbr: Part " + std::to_string(o->part) + " is unshaded (the worksheet path); pbr shades Parts 3 and 4";
  return "";
}

}  // namespace gp
