// gltf-preview-view: the window. While the picture changes it renders every frame with the
// headless path's renderer into a one-sample OffscreenTarget and blits it to the window; once
// the picture has been still for kSettle it renders the full-quality frame once, through the
// SupersampledTarget of `gltf-preview render` (so the two are byte-identical), and keeps
// presenting it. Screenshots are read back from the window after the swap (or before it,
// where the front buffer cannot be read), so a screenshot is what the person sees.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "image/image.h"
#include "image/metrics.h"
#include "malloc_tunables.h"
#include "options.h"
#include "platform/glfw_context.h"
#include "render/offscreen.h"
#include "render/renderer.h"
#include "render/window_target.h"
#include "window/view_document.h"
#include "window/view_orbit.h"
#include "window/view_watch.h"

namespace fs = std::filesystem;
using namespace gp;

namespace {

using namespace gp::exit_code;

const char* kUsageText = R"(gltf-preview-view: the interactive window of gltf-preview

Usage:
  gltf-preview view SCENE [options] [--screenshot FILE --frames N] [--resize WxH]

Takes the shared options of `gltf-preview render` (--size, --scene, --camera, --part,
--shading, --tangent-frame, --env, --env-size, --env-rotate, --exposure, --tonemap,
--roughness, --no-cache, --background, --ssaa, --msaa, --limit, --timings, -q, -v), with its defaults; the
others (the outputs, --reference, the batch and worker options, --backend, --renderer) are
refused by name (exit 1).
While the camera moves (or the scene reloads, or a key changes the picture) the window draws
one sample per pixel; once the picture has been still for 150 ms it draws the --ssaa / --msaa
frame of `render` once and keeps showing it. The title says which.
  --screenshot FILE   with --frames: write the window's picture after the last frame, then exit;
                      alone: the file the S key writes (screenshots wait for the picture at rest)
  --frames N          render N frames (vsync off), the last one at rest (full quality), then
                      exit (after the screenshot, if any)
  --resize WxH        scripted: resize the window to WxH after the first frame; the last frame
                      and the screenshot come after the new framebuffer size is in effect
  --timings           on exit, the one-sample frame times (median, min, max in ms; the draw,
                      the blit and the swap apart, each finished before the next) and the
                      full-quality frame's time as JSON on stderr
  --drop PATH         scripted: drop PATH onto the window before the first frame (repeatable)
  --keys KEYS         scripted: press KEYS (e.g. 3TB) in order before the first frame
  --until-reloads K   scripted: run until the scene has reloaded K times (file changes or
                      drops), then end as --frames does (screenshot, exit)
)";

const char* kKeysText = R"(Keys and mouse:
  left drag           orbit around the target
  right / middle drag pan
  scroll              dolly (closer / farther)
  F                   frame the scene (keep the direction)
  R                   reset to the current camera's own pose
  C                   next camera: the scene's glTF cameras, then the auto camera
  1 2 3 4             worksheet part (with shading auto: the worksheet path, as --part N)
  P                   shading: auto -> worksheet -> pbr (--shading)
  B                   background on / off (environment or the background colour)
  N                   bump mapping on / off (Part 4 <-> Part 3)
  T                   tangent frame: auto -> worksheet -> uv -> gltf
  S                   screenshot (PNG of the window at rest; --screenshot FILE, else
                      SCENE-view-K.png)
  H                   print this list
  Esc, Q              quit
Drop a .gltf / .glb onto the window to open it, or a folder of six faces (px nx py ny pz nz)
to use it as the environment. The scene reloads when its file or an image it uses changes.
)";

using Clock = std::chrono::steady_clock;

// How long the picture must be still before the full-quality frame is drawn.
constexpr std::chrono::milliseconds kSettle{150};

const char* tangentName(TangentFrameRequest t) {
  switch (t) {
    case TangentFrameRequest::Worksheet: return "worksheet";
    case TangentFrameRequest::Uv: return "uv";
    case TangentFrameRequest::Gltf: return "gltf";
    default: return "auto";
  }
}

// The T key's cycle: auto -> worksheet -> uv -> gltf -> auto.
TangentFrameRequest nextTangentFrame(TangentFrameRequest t) {
  switch (t) {
    case TangentFrameRequest::Auto: return TangentFrameRequest::Worksheet;
    case TangentFrameRequest::Worksheet: return TangentFrameRequest::Uv;
    case TangentFrameRequest::Uv: return TangentFrameRequest::Gltf;
    default: return TangentFrameRequest::Auto;
  }
}

// Scripted input for tests: what a person would do, applied before the first frame.
struct ViewScript {
  int resize_w = 0, resize_h = 0;  // --resize WxH (after the first frame)
  std::vector<std::string> drops;  // --drop PATH, each as one drop
  std::string keys;  // --keys KEYS, pressed in order
  int until_reloads = 0;  // --until-reloads K
};

class Viewer {
 public:
  Viewer(const Options& o, const ViewScript& script)
      : o_(o),
        script_(script),
        resize_w_(script.resize_w),
        resize_h_(script.resize_h),
        doc_(loadOptions(o, LoadPurpose::Window)),
        settings_(renderSettings(o)),
        bg_(o.background) {
    if (o.roughness) {
      PrefilterOptions po;
      if (!o.no_cache) po.cache_dir = defaultCacheDir();
      doc_.prefilterWith(po);
    }
    if (!o.no_cache) prepare_.cache_dir = defaultCacheDir();
  }

  int run();

 private:
  bool scripted() const { return o_.frames > 0 || script_.until_reloads > 0; }

  void message(const std::string& m) {
    if (o_.verbosity >= 1 || scripted()) std::cerr << "gltf-preview-view: " << m << "\n";
  }
  // Errors go to stderr and stay in the title until the next good load.
  void showError(const std::string& m) {
    std::cerr << "gltf-preview-view: " << m << "\n";
    error_ = m;
    updateTitle();
  }

  void resolveBackground();
  void updateSettings();
  void reportUploads(const char* after);
  bool commitScene(bool first);
  void reloadFromDisk();
  void pictureChanged();
  void drawMoving(int w, int h);
  bool drawStill(int w, int h);
  void present(int w, int h);
  std::vector<uint8_t> readWindow(WindowBuffer buffer, int w, int h);
  bool writeShot(const std::string& path, const std::vector<uint8_t>& px, int w, int h);
  bool probeFrontBuffer();
  std::string nextScreenshotPath();
  void updateTitle();
  void installCallbacks();
  void onKey(int key);
  void onDrop(const std::vector<std::string>& paths);

  const Options& o_;
  const ViewScript& script_;
  int resize_w_, resize_h_;
  GlfwWindow window_;
  Renderer renderer_;
  OffscreenTarget target_;  // the picture while it changes: one sample per pixel
  SupersampledTarget full_;  // the picture at rest: --ssaa / --msaa, as `render` draws it
  StillPicture still_pic_;  // full_'s picture, presented until the picture changes
  bool still_ = false;  // still_pic_ holds the picture at rest and is what is presented
  int still_failed_w_ = 0, still_failed_h_ = 0;  // the size whose full-quality frame failed
  double still_ms_ = 0;  // the last full-quality frame: draw, read back, upload
  Clock::time_point changed_at_ = Clock::now();
  ViewDocument doc_;
  ViewCamera camera_;
  FileWatcher watcher_;
  RenderSettings settings_;
  std::optional<Background> bg_;  // --background or the B key; unset: the part's default
  bool renderer_has_scene_ = false;
  bool camera_selected_ = false;

  // Input state, in window coordinates. The cursor position is the one the events carry (the
  // cursor-position callbacks, in order), not the pointer's position when they are handled.
  int drag_button_ = -1;
  bool cursor_known_ = false;
  double last_x_ = 0, last_y_ = 0;
  int fb_w_ = 0, fb_h_ = 0;

  std::optional<Clock::time_point> reload_at_;
  std::vector<double> frame_ms_;
  std::vector<double> draw_ms_, blit_ms_, swap_ms_;  // --timings: the parts of each moving frame
  double title_ms_sum_ = 0;
  int title_frames_ = 0;
  double title_ms_ = 0;
  Clock::time_point title_updated_ = Clock::now();
  int screenshot_counter_ = 0;
  bool screenshot_requested_ = false;
  bool front_readable_ = false;
  int exit_code_ = kOk;
  std::string error_;  // the last error, shown in the title
  PrepareOptions prepare_;  // the cache of the environment's preparation (--no-cache: none)
};

// Anything that changes the picture: back to one sample per pixel until it is still again.
void Viewer::pictureChanged() {
  changed_at_ = Clock::now();
  if (still_) {
    still_ = false;
    updateTitle();
  }
}

// The background of the current part: --background or the B key's, else the part's default.
void Viewer::resolveBackground() {
  Options tmp;
  tmp.part = settings_.part;
  tmp.background = bg_;
  settings_.background = resolvedBackground(tmp);
}

// A key changed the settings: the renderer keeps the scene it holds (geometry, textures, the
// cube) and only selects, compiles and uploads what the new settings read that it lacks.
void Viewer::updateSettings() {
  pictureChanged();
  resolveBackground();
  if (!doc_.hasScene()) return;
  std::string err;
  doc_.prepare(settings_, prepare_);
  renderer_has_scene_ = renderer_has_scene_ ? renderer_.configure(settings_, &err)
                                            : renderer_.setScene(doc_.scene(), settings_, &err);
  if (!renderer_has_scene_) showError(doc_.path() + ": " + err);
  else reportUploads("settings");
  updateTitle();
}

// -v (and scripted runs): what the renderer has uploaded so far, after each scene and each
// change of settings; a key never adds geometry or a cube (tests/window/tests.cmake).
void Viewer::reportUploads(const char* after) {
  const Renderer::Uploads& u = renderer_.uploads();
  std::ostringstream m;
  m << "uploads after " << after << " (part " << settings_.part << ", shading "
    << (settings_.shading == Shading::Pbr ? "pbr" : settings_.shading == Shading::Worksheet ? "worksheet"
                                                                                            : "auto")
    << ", tangents " << tangentName(settings_.tangent_frame) << ", background "
    << (settings_.background.mode == BackgroundMode::Env ? "env" : "colour") << "): meshes " << u.meshes
    << ", vertex attributes " << u.vertex_attributes << ", textures " << u.textures << ", environments "
    << u.environments << ", prefiltered " << u.prefiltered << ", brdf tables " << u.brdf_tables << ", variants "
    << renderer_.compiledVariants();
  message(m.str());
}

// Hands the document's new scene to the renderer and the camera; on a renderer failure puts
// the last good scene back, so the window keeps showing something.
bool Viewer::commitScene(bool first) {
  pictureChanged();
  for (const auto& w : doc_.scene().warnings)
    if (o_.verbosity >= 1) std::cerr << "warning: " << doc_.path() << ": " << w << "\n";
  std::string err;
  doc_.prepare(settings_, prepare_);
  if (!renderer_.setScene(doc_.scene(), settings_, &err)) {
    const std::string why = doc_.path() + ": " + err;
    doc_.revert(why);
    doc_.prepare(settings_, prepare_);
    renderer_has_scene_ = doc_.hasScene() && renderer_.setScene(doc_.scene(), settings_, &err);
    showError(why);
    return false;
  }
  renderer_has_scene_ = true;
  reportUploads("scene");
  doc_.dropPrevious();
  error_.clear();
  bool camera_ok = true;
  if (!camera_selected_) {
    if (!camera_.select(doc_.scene(), first ? o_.camera : "", &err)) {
      // A bad --camera: say so, and show the scene through its default camera meanwhile.
      camera_ok = false;
      showError(doc_.path() + ": " + err);
      camera_.select(doc_.scene(), "", &err);
    }
    camera_selected_ = true;
  } else {
    camera_.rebind(doc_.scene());  // a reload keeps the camera
  }
  const std::vector<std::string> watched = doc_.watchedFiles();
  if (!watcher_.watch(watched, &err)) message("not watching for changes: " + err);
  else if (o_.verbosity >= 2) message("watching " + std::to_string(watched.size()) + " files");
  updateTitle();
  return camera_ok;
}

void Viewer::reloadFromDisk() {
  if (doc_.path().empty()) return;
  if (doc_.reload()) {
    if (commitScene(false)) message("reloaded " + doc_.path());
  } else {
    showError(doc_.error());
    // Keep watching: the next save may fix it (and the image list may have changed).
    std::string err;
    std::vector<std::string> files = doc_.watchedFiles();
    if (files.empty()) files.push_back(doc_.path());
    watcher_.watch(files, &err);
  }
}

void Viewer::onDrop(const std::vector<std::string>& paths) {
  const bool had_scene = doc_.hasScene();
  const std::string old_path = doc_.path();
  if (doc_.applyDrop(paths)) {
    // Another file starts from its own camera; a new environment keeps the person's view.
    if (doc_.path() != old_path) camera_selected_ = false;
    if (commitScene(!had_scene)) message("opened " + doc_.path() + (doc_.env().empty() ? "" : " with environment " + doc_.env()));
  } else {
    showError(doc_.error());
  }
}

void Viewer::updateTitle() {
  std::ostringstream t;
  t << "gltf-preview - " << (doc_.path().empty() ? "(no scene)" : fs::path(doc_.path()).filename().string())
    << " - part " << settings_.part << " - " << camera_.label() << " - tangents "
    << tangentName(settings_.tangent_frame) << " - shading "
    << (settings_.shading == Shading::Pbr ? "pbr" : settings_.shading == Shading::Worksheet ? "worksheet"
                                                                                            : "auto");
  // Which picture is shown, and the time of the last frame of that kind.
  char q[96];
  if (still_)
    std::snprintf(q, sizeof q, " - at rest: ssaa %d, msaa %d - %.1f ms", full_.ssaa(), full_.msaa(), still_ms_);
  else
    std::snprintf(q, sizeof q, " - moving: 1 sample per pixel - %.1f ms", title_ms_);
  t << q;
  if (!error_.empty()) t << " - error: " << error_.substr(0, 200);
  window_.setTitle(t.str());
}

std::string Viewer::nextScreenshotPath() {
  if (!o_.screenshot.empty()) return o_.screenshot;
  const std::string stem = doc_.path().empty() ? "gltf-preview" : fs::path(doc_.path()).stem().string();
  for (;;) {
    const std::string p = stem + "-view-" + std::to_string(++screenshot_counter_) + ".png";
    std::error_code ec;
    if (!fs::exists(p, ec)) return p;
  }
}

// Reads the window's default framebuffer, top row first: GL_FRONT after the swap (the frame
// just presented), or GL_BACK before it (the same pixels) where front reads do not work.
std::vector<uint8_t> Viewer::readWindow(WindowBuffer buffer, int w, int h) {
  std::string err;
  std::vector<uint8_t> px = readWindowPixels(buffer, w, h, &err);
  if (px.empty()) showError(err + " for a screenshot");
  return px;
}

bool Viewer::writeShot(const std::string& path, const std::vector<uint8_t>& px, int w, int h) {
  if (px.empty()) return false;
  std::string err;
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (!writeImage(path, w, h, 4, px.data(), &err)) {
    showError(err);
    return false;
  }
  message("wrote " + path + " (" + std::to_string(w) + "x" + std::to_string(h) + ", read from the " +
          (front_readable_ ? "front buffer after the swap)" : "back buffer before the swap)"));
  return true;
}

// Mesa's software GLX (llvmpipe under Xvfb) presents with XPutImage and keeps no front
// buffer to read: GL_FRONT reads back zeros there. One presented frame of a known colour
// tells which read shows the presented picture.
bool Viewer::probeFrontBuffer() {
  clearToGrey(0, 0.2f);
  window_.swapBuffers();
  std::string err;  // a read that fails shows nothing presented
  const std::vector<uint8_t> px = readWindowPixels(WindowBuffer::Front, 1, 1, &err);
  return px.size() == 4 && std::abs(int(px[0]) - 51) <= 1 && std::abs(int(px[1]) - 51) <= 1 &&
         std::abs(int(px[2]) - 51) <= 1;
}

// Without a scene the window is grey, at either quality.
void clearNoScene(unsigned fbo) { clearToGrey(fbo, 0.2f); }

// While the picture changes: the renderer draws one sample per pixel into its framebuffer
// object, which present() blits to the window's back buffer.
void Viewer::drawMoving(int w, int h) {
  if (target_.width() != w || target_.height() != h || !target_.drawFramebuffer()) {
    std::string err;
    if (!target_.create(w, h, 0, &err)) {
      showError(err);
      return;
    }
  }
  if (doc_.hasScene() && renderer_has_scene_) {
    // Projection and M_tex follow this frame's camera and framebuffer size.
    const CameraMatrices m = cameraMatrices(camera_.pose(w, h), w, h, renderer_.reversedZ());
    renderer_.draw(m, target_.drawFramebuffer(), w, h);
  } else {
    clearNoScene(target_.drawFramebuffer());
  }
  bindWindowFramebuffer();
}

// At rest: the picture of `gltf-preview render` (--ssaa, --msaa and their defaults), drawn and
// read back by the same SupersampledTarget, uploaded once into still_pic_ for present().
// False (the one-sample picture stays) where the supersampled target cannot be made.
bool Viewer::drawStill(int w, int h) {
  if (w == still_failed_w_ && h == still_failed_h_) return false;
  const Clock::time_point t0 = Clock::now();
  if (full_.width() != w || full_.height() != h) {
    std::string err;
    if (!full_.create(w, h, glSsaa(o_), glMsaa(o_), &err)) {
      still_failed_w_ = w;
      still_failed_h_ = h;
      full_ = SupersampledTarget();
      showError("the full-quality frame (--ssaa " + std::to_string(glSsaa(o_)) + "): " + err);
      return false;
    }
  }
  const bool scene = doc_.hasScene() && renderer_has_scene_;
  std::vector<uint8_t> px;
  if (scene) {
    full_.draw(renderer_, camera_.pose(w, h));
    px = full_.read();  // top row first
  }
  if (std::string err; !still_pic_.upload(scene ? px.data() : nullptr, w, h, &err)) {
    still_failed_w_ = w;
    still_failed_h_ = h;
    showError(err);
    return false;
  }
  if (!scene) clearNoScene(still_pic_.framebuffer());
  still_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  still_ = true;
  updateTitle();
  return true;
}

// Blits the picture at rest, or else the last one-sample picture, to the window's back buffer.
void Viewer::present(int w, int h) {
  blitToWindow(still_ ? still_pic_.framebuffer() : target_.drawFramebuffer(), w, h);
}

void Viewer::onKey(int key) {
  const int w = fb_w_, h = fb_h_;
  switch (key) {
    case '1':
    case '2':
    case '3':
    case '4':
      settings_.part = key - '0';
      // A part chosen explicitly is the worksheet's, as --part N on the command line.
      if (settings_.shading == Shading::Auto) settings_.shading = Shading::Worksheet;
      updateSettings();
      break;
    case 'P':
      settings_.shading = settings_.shading == Shading::Auto        ? Shading::Worksheet
                          : settings_.shading == Shading::Worksheet ? Shading::Pbr
                                                                    : Shading::Auto;
      updateSettings();
      break;
    case 'B': {
      const bool env_now = settings_.background.mode == BackgroundMode::Env;
      if (env_now) {
        Background b;
        b.mode = BackgroundMode::Color;
        if (o_.background && o_.background->mode != BackgroundMode::Env) b = *o_.background;
        bg_ = b;
      } else {
        bg_ = Background{BackgroundMode::Env, glm::vec3(0.0f)};
      }
      updateSettings();
      break;
    }
    case 'N':
      settings_.part = settings_.part == 4 ? 3 : 4;
      if (settings_.shading == Shading::Auto) settings_.shading = Shading::Worksheet;
      updateSettings();
      break;
    case 'T':
      settings_.tangent_frame = nextTangentFrame(settings_.tangent_frame);
      updateSettings();
      break;
    case 'F':
      camera_.frame(w, h);
      pictureChanged();
      updateTitle();
      break;
    case 'R':
      camera_.reset();
      pictureChanged();
      updateTitle();
      break;
    case 'C':
      camera_.cycle();
      pictureChanged();
      updateTitle();
      break;
    case 'S': screenshot_requested_ = true; break;
    case 'H': std::cout << kKeysText << std::flush; break;
    case kKeyEscape:
    case 'Q': window_.requestClose(); break;
    default: break;
  }
}

// The window's events, through its listener: keys, the drag (orbit or pan), scroll and drops.
void Viewer::installCallbacks() {
  WindowListener l;
  l.key_pressed = [this](int key) { onKey(key); };
  l.mouse_button = [this](int button, bool pressed) {
    if (pressed && drag_button_ < 0) {
      drag_button_ = button;
      // The drag starts where the last cursor-position event put the cursor. Asking the X
      // server (cursorPosition) gives where the pointer is now: after a quick flick, press,
      // motion and release handled in one poll, that is already the end, and the drag would
      // add up to nothing. Only before any cursor event is the server's answer the best one.
      if (!cursor_known_) {
        window_.cursorPosition(&last_x_, &last_y_);
        cursor_known_ = true;
      }
    } else if (!pressed && button == drag_button_) {
      drag_button_ = -1;
    }
  };
  l.cursor_moved = [this](double x, double y) {
    const double dx = x - last_x_, dy = y - last_y_;
    last_x_ = x;
    last_y_ = y;
    cursor_known_ = true;
    if (drag_button_ < 0 || !doc_.hasScene()) return;
    pictureChanged();
    int ww = 1, wh = 1;
    window_.windowSize(&ww, &wh);
    if (drag_button_ == kMouseLeft) {
      // Half a turn across the window's height, whatever its size.
      const double k = 3.14159265358979 / double(std::max(wh, 1));
      camera_.rotate(dx * k, -dy * k, fb_w_, fb_h_);
    } else {
      // Pan in framebuffer pixels, so the scene stays under the cursor on HiDPI screens too.
      const double sx = double(fb_w_) / double(std::max(ww, 1));
      const double sy = double(fb_h_) / double(std::max(wh, 1));
      camera_.pan(dx * sx, dy * sy, fb_w_, fb_h_);
    }
  };
  l.scrolled = [this](double yoffset) {
    if (!doc_.hasScene()) return;
    camera_.dolly(yoffset, fb_w_, fb_h_);
    pictureChanged();
  };
  l.dropped = [this](const std::vector<std::string>& paths) { onDrop(paths); };
  window_.setListener(std::move(l));
}

int Viewer::run() {
  const std::string& input = o_.inputs.front();
  const bool loaded = doc_.load(input, o_.env);
  if (!loaded && scripted()) {
    std::cerr << doc_.error() << "\n";
    return kInput;
  }
  std::string err;
  if (!window_.create(o_.width, o_.height, "gltf-preview", &err)) {
    std::cerr << "gltf-preview-view: " << err << "\n";
    return kGl;
  }
  if (!renderer_.init(&err)) {
    std::cerr << "gltf-preview-view: " << err << "\n";
    return kGl;
  }
  if (o_.verbosity >= 2) std::cerr << "gltf-preview-view: " << window_.description() << "\n";
  // Scripted runs (tests, benchmarks) measure frames, so they must not wait for vsync.
  window_.setSwapInterval(scripted() ? 0 : 1);
  installCallbacks();
  resolveBackground();
  if (loaded) {
    if (!commitScene(true) && scripted()) return doc_.hasScene() ? kInput : kGl;
  } else {
    showError(doc_.error());
    std::vector<std::string> files{input};
    watcher_.watch(files, &err);
  }

  front_readable_ = probeFrontBuffer();
  window_.framebufferSize(&fb_w_, &fb_h_);
  for (const auto& d : script_.drops) onDrop({d});
  // The window's key codes for digits and letters are their ASCII (upper case) codes.
  for (const char c : script_.keys) onKey(std::toupper(static_cast<unsigned char>(c)));
  if (o_.verbosity >= 2)
    message(front_readable_ ? "screenshots read the front buffer after the swap"
                            : "the front buffer cannot be read here: screenshots read the back buffer before the swap");

  // Scripted resize: after frame 1 the window is resized; the run ends once a frame has been
  // drawn at the new framebuffer size.
  enum class Resize { None,
                      Pending,
                      Waiting,
                      Done } resize = resize_w_ > 0 ? Resize::Pending : Resize::None;
  int frames_at_final_size = 0;
  int frame = 0;
  int shown_w = 0, shown_h = 0;  // the framebuffer size of the last frame
  bool last_moving = false;  // the last frame drew one sample per pixel
  Clock::time_point last_swap = Clock::now();
  while (!window_.shouldClose()) {
    // At rest nothing is drawn until an event (or a file change, polled) changes the picture.
    if (still_ && !scripted()) window_.waitEvents(0.1);
    else window_.pollEvents();
    if (watcher_.changed()) reload_at_ = Clock::now() + std::chrono::milliseconds(150);
    // Debounced: a save often arrives as several events (write, rename, attributes).
    if (reload_at_ && Clock::now() >= *reload_at_) {
      reload_at_.reset();
      reloadFromDisk();
    }
    if (resize == Resize::Waiting) {
      int ww = 0, wh = 0;
      window_.windowSize(&ww, &wh);
      if (ww == resize_w_ && wh == resize_h_) resize = Resize::Done;
      else if (frame > o_.frames + 200) {
        std::cerr << "gltf-preview-view: the window did not take the size " << resize_w_ << "x" << resize_h_
                  << " (it is " << ww << "x" << wh << ")\n";
        return kGl;
      }
    }
    window_.framebufferSize(&fb_w_, &fb_h_);
    if (fb_w_ <= 0 || fb_h_ <= 0) {  // minimised
      window_.waitEvents(0.1);
      continue;
    }
    if (fb_w_ != shown_w || fb_h_ != shown_h) {  // a resize changes the picture too
      pictureChanged();
      shown_w = fb_w_;
      shown_h = fb_h_;
    }
    const bool last = scripted() && frame + 1 >= o_.frames &&
                      doc_.loads() - 1 >= script_.until_reloads &&
                      (resize == Resize::None || (resize == Resize::Done && frames_at_final_size >= 1));
    // A scripted run's frames stand for a moving picture until its last, which is at rest.
    const bool rest = scripted() ? last : Clock::now() - changed_at_ >= kSettle;
    const bool moving = !rest || (!still_ && !drawStill(fb_w_, fb_h_));
    // --timings splits a moving frame: the draw, the blit and the swap, each finished
    // (glFinish) before the next starts, so that llvmpipe's deferred work is counted where
    // it is asked for.
    const Clock::time_point t_draw = Clock::now();
    if (moving) drawMoving(fb_w_, fb_h_);
    if (last && !still_) return kGl;  // the error is on stderr already
    if (o_.timings) finishRendering();
    const Clock::time_point t_blit = Clock::now();
    present(fb_w_, fb_h_);
    if (o_.timings) finishRendering();
    const Clock::time_point t_swap = Clock::now();
    // Screenshots are of the picture at rest: S waits for it.
    const bool capture = rest && (screenshot_requested_ || (last && !o_.screenshot.empty()));
    const std::string shot_path =
        !capture ? "" : last && !o_.screenshot.empty() ? o_.screenshot
                                                       : nextScreenshotPath();
    if (capture) screenshot_requested_ = false;
    std::vector<uint8_t> shot;
    if (capture && !front_readable_) shot = readWindow(WindowBuffer::Back, fb_w_, fb_h_);
    window_.swapBuffers();
    const Clock::time_point t_swapped = Clock::now();
    if (capture && front_readable_) shot = readWindow(WindowBuffer::Front, fb_w_, fb_h_);
    ++frame;
    const Clock::time_point now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_swap).count();
    last_swap = now;
    // Frame times are those of one-sample frames, one after the other.
    if (frame > 1 && moving && last_moving) {
      frame_ms_.push_back(ms);
      auto span = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
      draw_ms_.push_back(span(t_draw, t_blit));
      blit_ms_.push_back(span(t_blit, t_swap));
      swap_ms_.push_back(span(t_swap, t_swapped));
      title_ms_sum_ += ms;
      ++title_frames_;
    }
    last_moving = moving;
    if (now - title_updated_ > std::chrono::milliseconds(500) && title_frames_ > 0) {
      title_ms_ = title_ms_sum_ / title_frames_;
      title_ms_sum_ = 0;
      title_frames_ = 0;
      title_updated_ = now;
      updateTitle();
    }
    if (capture && !writeShot(shot_path, shot, fb_w_, fb_h_)) {
      if (last) return kWrite;
      exit_code_ = kWrite;
    }
    if (last) break;
    if (resize == Resize::Pending) {
      window_.setWindowSize(resize_w_, resize_h_);
      resize = Resize::Waiting;
    } else if (resize == Resize::Done) {
      ++frames_at_final_size;
    }
  }
  if (o_.timings) {
    // The first intervals include first-use costs (shader linking on first draw, page-ins).
    const size_t warmup = std::min<size_t>(10, frame_ms_.size() / 10);
    const TimingSummary s = summarizeTimings(std::vector<double>(frame_ms_.begin() + long(warmup), frame_ms_.end()));
    auto median = [&](const std::vector<double>& v) {
      return summarizeTimings(std::vector<double>(v.begin() + long(std::min(warmup, v.size())), v.end())).median;
    };
    std::fprintf(stderr,
                 "{\"frames\": %d, \"measured_frames\": %zu, \"width\": %d, \"height\": %d, "
                 "\"frame_ms_median\": %.3f, \"frame_ms_min\": %.3f, \"frame_ms_max\": %.3f, "
                 "\"draw_ms_median\": %.3f, \"blit_ms_median\": %.3f, \"swap_ms_median\": %.3f, "
                 "\"ssaa\": %d, \"msaa\": %d, \"still_frame_ms\": %.3f}\n",
                 frame, s.count, fb_w_, fb_h_, s.median, s.min, s.max, median(draw_ms_), median(blit_ms_),
                 median(swap_ms_), glSsaa(o_), glMsaa(o_), still_ms_);
  }
  return exit_code_;
}

// The shared options of the parser that the window does not honour: outputs, comparisons,
// batch and worker control, the headless backend and the CPU reference.
const std::vector<std::string> kNotForTheWindow = {
    "-o", "--output", "--out-dir", "--reference", "--tolerance", "-j", "--jobs", "--report", "--timeout",
    "--sandbox", "--backend", "--renderer", "--mask", "--spp"};

// Takes the view-only scripting options that the shared parser does not know.
std::string takeViewOptions(std::vector<std::string>* args, ViewScript* script) {
  for (size_t i = 0; i < args->size(); ++i) {
    const std::string a = (*args)[i];
    if (a != "--resize" && a != "--drop" && a != "--keys" && a != "--until-reloads") continue;
    if (i + 1 >= args->size()) return a + " needs a value";
    const std::string v = (*args)[i + 1];
    if (a == "--resize") {
      int w = 0, h = 0;
      if (v.find('x') == std::string::npos || std::sscanf(v.c_str(), "%dx%d", &w, &h) != 2 || w < 1 ||
          h < 1 || w > 16384 || h > 16384)
        return "--resize " + v + ": expected WxH, from 1 to 16384";
      script->resize_w = w;
      script->resize_h = h;
    } else if (a == "--until-reloads") {
      if (std::sscanf(v.c_str(), "%d", &script->until_reloads) != 1 || script->until_reloads < 1)
        return "--until-reloads needs K >= 1";
    } else if (a == "--drop") {
      script->drops.push_back(v);
    } else {
      for (const char c : v)
        if (!std::strchr("1234bntfrcshpBNTFRCSHP", c))
          return "--keys " + v + ": '" + std::string(1, c) + "' is not one of 1 2 3 4 B N T P F R C S H";
      script->keys += v;
    }
    args->erase(args->begin() + long(i), args->begin() + long(i) + 2);
    --i;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  // glibc's malloc tuned for large blocks (malloc_tunables.h); `gltf-preview view` set the
  // tunables already, so this returns at once there.
  gp::restartWithMallocTunables(argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args)
    if (a == "-h" || a == "--help") {
      std::cout << kUsageText << "\n"
                << kKeysText;
      return kOk;
    }
  ViewScript script;
  std::string e = takeViewOptions(&args, &script);
  Options o;
  if (e.empty()) e = parseOptions(args, &o, true);
  if (e.empty() && o.inputs.size() != 1) e = "view takes one SCENE";
  if (e.empty() && script.resize_w > 0 && o.frames < 1 && script.until_reloads < 1)
    e = "--resize needs --frames N";
  // The shared options the window has no use for are refused by name, never ignored.
  if (const std::string r = e.empty() ? refusedOption(o, kNotForTheWindow) : ""; !r.empty())
    e = r + " is not an option of the window (it is for gltf-preview render)";
  if (!e.empty()) {
    std::cerr << "gltf-preview-view: " << e << " (see --help)\n";
    return kUsage;
  }
  if (o.camera == "all") std::cerr << "gltf-preview-view: --camera all: starting with the first camera (C cycles)\n";
  return Viewer(o, script).run();
}
