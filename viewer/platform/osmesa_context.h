// A headless OpenGL context from OSMesa (llvmpipe): no display needed.
#pragma once

#include <memory>
#include <string>

namespace gp {

class OsmesaContext {
 public:
  OsmesaContext();
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  // Creates a core-profile context (4.5, else 3.3), makes it current and loads the GL
  // functions. False + `err` when no such context can be made.
  bool create(std::string* err);
  std::string description() const;  // renderer and version strings

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gp
