#pragma once
// An off-screen OpenGL 3.3 core context with a colour and depth buffer of a fixed size. The
// interface is all the renderer needs, so an EGL (surfaceless) backend can replace OSMesa, which
// Mesa removed in 25.1.
#include <memory>
#include <string>

#include "sim/render/image.hpp"

namespace rlnav {

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void make_current() = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // GL_RENDERER and GL_VERSION, for logs and reports.
  virtual std::string description() const = 0;
  // Finishes drawing and copies the colour buffer into `out` (RGB, row 0 at the top).
  virtual void read_rgb(Image& out) = 0;
};

// OSMesa (Mesa's llvmpipe software rasteriser). std::runtime_error saying what is missing when
// no 3.3 core context can be made; InputError for sizes outside 1..OSMESA_MAX_WIDTH/HEIGHT.
std::unique_ptr<GlContext> make_osmesa_context(int width, int height);

}  // namespace rlnav
