#pragma once
// An offscreen OpenGL core-profile context on OSMesa (Mesa's llvmpipe software
// rasteriser here). No window, no display: the renderer draws into its own
// framebuffer objects, so the context's default framebuffer is a 1x1 dummy.
//
// A context is current per thread. One context per renderer; when a process
// holds several, each user calls makeCurrent() before touching GL.

#include <memory>
#include <stdexcept>
#include <string>

namespace singulate::sim {

/// The graphics stack failed (no context, shader compile error, incomplete
/// framebuffer). Not an input problem: the environment cannot render.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OsMesaContext {
 public:
  /// Creates an OpenGL core-profile context, asking for 4.5 and falling back to
  /// 3.3. Throws RenderError when OSMesa can give neither. Leaves it current.
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// Makes this context current on the calling thread (a no-op when it is).
  /// Throws RenderError on failure.
  void makeCurrent();
  /// Whether this context is current on the calling thread.
  bool isCurrent() const;

  /// GL_VERSION string, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  const std::string& version() const { return version_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string version_;
};

}  // namespace singulate::sim
