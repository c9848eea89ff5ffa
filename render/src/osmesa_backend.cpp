#include <GL/osmesa.h>

#include <vector>

#include "gl_backend.hpp"

namespace freeway::render::detail {
namespace {

class OsMesaBackend final : public GlBackend {
 public:
  ~OsMesaBackend() override {
    if (!ctx_) return;
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx_);
  }

  bool make_current(int width, int height) override {
    if (!ctx_ && !create()) return false;
    if (width < 1 || height < 1) {
      error_ = "invalid framebuffer size";
      return false;
    }
    const bool resized = width != width_ || height != height_;
    if (resized) {
      buffer_.assign(std::size_t(width) * height, 0u);
      width_ = width;
      height_ = height;
    }
    if (!resized && OSMesaGetCurrentContext() == ctx_) return true;
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      error_ = "OSMesaMakeCurrent failed";
      return false;
    }
    return true;
  }

  GlProc proc_address(const char* name) const override { return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name)); }

  std::string name() const override { return "OSMesa " + profile_; }
  std::string error() const override { return error_; }

 private:
  bool create() {
    // No depth or stencil in the default framebuffer: the renderer brings its own.
    const int core[] = {OSMESA_FORMAT,
                        OSMESA_RGBA,
                        OSMESA_DEPTH_BITS,
                        0,
                        OSMESA_STENCIL_BITS,
                        0,
                        OSMESA_ACCUM_BITS,
                        0,
                        OSMESA_PROFILE,
                        OSMESA_CORE_PROFILE,
                        OSMESA_CONTEXT_MAJOR_VERSION,
                        3,
                        OSMESA_CONTEXT_MINOR_VERSION,
                        3,
                        0};
    const int compat[] = {OSMESA_FORMAT,
                          OSMESA_RGBA,
                          OSMESA_DEPTH_BITS,
                          0,
                          OSMESA_STENCIL_BITS,
                          0,
                          OSMESA_ACCUM_BITS,
                          0,
                          OSMESA_PROFILE,
                          OSMESA_COMPAT_PROFILE,
                          OSMESA_CONTEXT_MAJOR_VERSION,
                          3,
                          OSMESA_CONTEXT_MINOR_VERSION,
                          0,
                          0};
    if ((ctx_ = OSMesaCreateContextAttribs(core, nullptr))) {
      profile_ = "core 3.3";
    } else if ((ctx_ = OSMesaCreateContextAttribs(compat, nullptr))) {
      profile_ = "compatibility 3.0";
    } else if ((ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr))) {
      profile_ = "default";
    } else {
      error_ = "OSMesa could not create an OpenGL context";
      return false;
    }
    return true;
  }

  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned> buffer_;
  int width_ = 0, height_ = 0;
  std::string profile_;
  std::string error_;
};

}  // namespace

std::unique_ptr<GlBackend> make_osmesa_backend() {
  return std::make_unique<OsMesaBackend>();
}

}  // namespace freeway::render::detail
