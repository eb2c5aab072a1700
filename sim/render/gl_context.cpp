#include "sim/render/gl_context.hpp"

#include "sim/render/gl.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "core/error.hpp"

namespace rlnav {

namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(int w, int h) : w_(w), h_(h), buffer_(static_cast<std::size_t>(w) * h * 4) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_)
      throw std::runtime_error(
          "OSMesa could not create an OpenGL 3.3 core context (needs Mesa's gallium OSMesa with llvmpipe, "
          "Debian package libosmesa6)");
    make_current();
    // Row 0 of the buffer at the top, as images are stored.
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 33) {
      OSMesaDestroyContext(ctx_);
      throw std::runtime_error("OSMesa gave OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
                               "; rendering needs 3.3 core");
    }
  }
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w_, h_))
      throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(w_) + "x" + std::to_string(h_));
  }
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::string description() const override {
    return std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", OpenGL " +
           reinterpret_cast<const char*>(glGetString(GL_VERSION));
  }
  void read_rgb(Image& out) override {
    // glFinish makes OSMesa copy the frame into our buffer, already top row first; reading it
    // directly avoids glReadPixels' format conversion and a row flip.
    glFinish();
    if (out.width != w_ || out.height != h_) out = Image(w_, h_);
    const std::uint8_t* src = buffer_.data();
    std::uint8_t* dst = out.rgb.data();
    const std::size_t n = static_cast<std::size_t>(w_) * h_;
    for (std::size_t i = 0; i < n; ++i, src += 4, dst += 3) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    }
  }

 private:
  int w_, h_;
  std::vector<std::uint8_t> buffer_;
  OSMesaContext ctx_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context(int width, int height) {
  // OSMesa's limit (SWRAST_MAX_WIDTH/HEIGHT); OSMesaGetIntegerv would need a current context.
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) + ": must be 1..16384 each");
  return std::make_unique<OsMesaContext>(width, height);
}

}  // namespace rlnav
