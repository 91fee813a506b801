// Headless OpenGL contexts: OSMesa (llvmpipe) or EGL (surfaceless or device platform).
// Both libraries are opened at run time, so the tool starts where either is missing
// (OSMesa is gone from Mesa 25.1 on) and a headless render never loads X11 through OSMesa.
#pragma once

#include <memory>
#include <string>

namespace gp {

class HeadlessContext {
 public:
  virtual ~HeadlessContext() = default;
  // Creates a core-profile context (4.5, else 3.3), makes it current and loads the GL
  // functions. False + `err` when no such context can be made.
  virtual bool create(std::string* err) = 0;
  virtual std::string backend() const = 0;  // "osmesa" or "egl"
  std::string description() const;  // backend, renderer and version strings
};

class OsmesaContext : public HeadlessContext {
 public:
  OsmesaContext();
  ~OsmesaContext() override;
  bool create(std::string* err) override;
  std::string backend() const override { return "osmesa"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class EglContext : public HeadlessContext {
 public:
  EglContext();
  ~EglContext() override;
  bool create(std::string* err) override;
  std::string backend() const override { return "egl"; }
  std::string platform() const;  // "device (NAME)" or "surfaceless"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// `backend`: "osmesa", "egl" (no fallback: failure is reported), or "auto" (OSMesa, then
// EGL). Returns the created, current context, or nullptr + `err`.
std::unique_ptr<HeadlessContext> createHeadlessContext(const std::string& backend, std::string* err);

}  // namespace gp
