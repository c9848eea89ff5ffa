#pragma once
// A provider of OpenGL contexts. The renderer draws only into its own framebuffer
// objects, so a backend need not offer a default framebuffer (EGL surfaceless works).

#include <memory>
#include <string>

namespace freeway::render::detail {

/// An untyped OpenGL entry point, cast to its real type by GlApi.
using GlProc = void (*)();

class GlBackend {
 public:
  virtual ~GlBackend() = default;
  /// Makes the context current on the calling thread (creating it on first use), with
  /// a default framebuffer of at least width x height if the backend has one. False on
  /// failure; error() says why.
  virtual bool make_current(int width, int height) = 0;
  /// The entry point `name` of the current context, or null.
  virtual GlProc proc_address(const char* name) const = 0;
  /// Short description, e.g. "OSMesa core 3.3".
  virtual std::string name() const = 0;
  /// Why the last make_current() failed.
  virtual std::string error() const = 0;
};

/// OSMesa: software rendering (Mesa llvmpipe). Tries a core 3.3 profile, then a
/// compatibility profile, then a plain context. Built when libosmesa6-dev is present.
std::unique_ptr<GlBackend> make_osmesa_backend();

/// EGL without a window system: Mesa's software device (llvmpipe) or its surfaceless
/// platform, with the same profiles as OSMesa. Built when libegl-dev is present.
std::unique_ptr<GlBackend> make_egl_backend();

/// The backends this build has, in the order "auto" tries them: "osmesa", "egl".
const char* const* built_backends();

/// A backend whose context is current at width x height: `choice` "osmesa" or "egl" (that
/// one only), or "" / "auto" (the environment variable FREEWAY_GL when set, else OSMesa
/// where it is built and works, else EGL). Throws std::runtime_error with the reason when
/// the choice is unknown or not built, or no backend can make a context.
std::unique_ptr<GlBackend> open_backend(const std::string& choice, int width, int height);

}  // namespace freeway::render::detail
