#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <string>

#include "gl_backend.hpp"

namespace freeway::render::detail {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

/// EGL keeps one display per platform and device in a process, shared by every renderer's
/// backend: it is initialised once and never terminated. eglTerminate would release the
/// other renderers' contexts too, and it unloads Mesa's driver, which keeps 112 bytes from a
/// context's first draw that leak checkers then report without a name to suppress.
std::mutex display_mutex;
std::set<EGLDisplay> initialised;

bool acquire_display(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(display_mutex);
  if (initialised.count(d)) return true;
  EGLint major = 0, minor = 0;
  if (!eglInitialize(d, &major, &minor)) return false;
  initialised.insert(d);
  return true;
}

/// EGL without a window system: Mesa's software device (llvmpipe, the rasteriser OSMesa
/// uses) through EGL_EXT_platform_device, else Mesa's surfaceless platform. The context
/// is made current without a surface (EGL_KHR_surfaceless_context), or with a 16 x 16
/// pbuffer where that extension is missing: the renderer draws into its own framebuffers.
class EglBackend final : public GlBackend {
 public:
  ~EglBackend() override {
    if (display_ == EGL_NO_DISPLAY) return;
    if (eglGetCurrentContext() == ctx_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(display_, ctx_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    eglReleaseThread();
  }

  bool make_current(int width, int height) override {
    if (ctx_ == EGL_NO_CONTEXT && !create()) return false;
    if (width < 1 || height < 1) {
      error_ = "invalid framebuffer size";
      return false;
    }
    if (eglGetCurrentContext() == ctx_) return true;
    if (!eglMakeCurrent(display_, surface_, surface_, ctx_)) {
      error_ = "eglMakeCurrent failed (error 0x" + hex(eglGetError()) + ")";
      return false;
    }
    return true;
  }

  GlProc proc_address(const char* name) const override { return reinterpret_cast<GlProc>(eglGetProcAddress(name)); }

  std::string name() const override { return "EGL " + profile_; }
  std::string error() const override { return error_; }

 private:
  static std::string hex(EGLint v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04x", unsigned(v));
    return buf;
  }

  /// The display of Mesa's software device, or EGL_NO_DISPLAY.
  EGLDisplay software_device() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client, "EGL_EXT_platform_device")) return EGL_NO_DISPLAY;
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (!query_devices || !query_string) return EGL_NO_DISPLAY;
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (!query_devices(16, devices, &n)) return EGL_NO_DISPLAY;
    for (EGLint i = 0; i < n; ++i) {
      if (!has_extension(query_string(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software")) continue;
      EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (d != EGL_NO_DISPLAY) {
        platform_ = "device";
        return d;
      }
    }
    return EGL_NO_DISPLAY;
  }

  bool open_display() {
    EGLDisplay d = software_device();
    if (d == EGL_NO_DISPLAY &&
        has_extension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_MESA_platform_surfaceless")) {
      d = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      platform_ = "surfaceless";
    }
    if (d == EGL_NO_DISPLAY) {
      error_ = "no EGL software device or surfaceless platform (libegl-mesa0 missing?)";
      return false;
    }
    if (!acquire_display(d)) {
      error_ = "eglInitialize failed (error 0x" + hex(eglGetError()) + ")";
      return false;
    }
    display_ = d;
    return true;
  }

  bool create() {
    if (display_ == EGL_NO_DISPLAY && !open_display()) return false;
    if (!eglBindAPI(EGL_OPENGL_API)) {
      error_ = "EGL has no desktop OpenGL";
      return false;
    }
    const bool surfaceless = has_extension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context");
    // No depth or stencil in the default framebuffer: the renderer brings its own.
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                     surfaceless ? 0 : EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1) {
      error_ = "no EGL configuration for desktop OpenGL";
      return false;
    }
    const EGLint core[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    const EGLint compat[] = {EGL_CONTEXT_MAJOR_VERSION,
                             3,
                             EGL_CONTEXT_MINOR_VERSION,
                             0,
                             EGL_CONTEXT_OPENGL_PROFILE_MASK,
                             EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                             EGL_NONE};
    if ((ctx_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, core)) != EGL_NO_CONTEXT) {
      profile_ = "core 3.3";
    } else if ((ctx_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, compat)) != EGL_NO_CONTEXT) {
      profile_ = "compatibility 3.0";
    } else if ((ctx_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr)) != EGL_NO_CONTEXT) {
      profile_ = "default";
    } else {
      error_ = "EGL could not create an OpenGL context (error 0x" + hex(eglGetError()) + ")";
      return false;
    }
    profile_ += " (" + platform_ + ")";
    if (!surfaceless) {
      const EGLint pbuffer[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
      surface_ = eglCreatePbufferSurface(display_, config, pbuffer);
      if (surface_ == EGL_NO_SURFACE) {
        error_ = "eglCreatePbufferSurface failed (error 0x" + hex(eglGetError()) + ")";
        return false;
      }
    }
    return true;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
  std::string platform_;
  std::string profile_;
  std::string error_;
};

}  // namespace

std::unique_ptr<GlBackend> make_egl_backend() {
  return std::make_unique<EglBackend>();
}

}  // namespace freeway::render::detail
