#include "gl_backend.hpp"

#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace freeway::render::detail {
namespace {

const char* const kBuilt[] = {
#ifdef FREEWAY_HAVE_OSMESA
    "osmesa",
#endif
#ifdef FREEWAY_HAVE_EGL
    "egl",
#endif
    nullptr};

std::unique_ptr<GlBackend> make(const std::string& name) {
#ifdef FREEWAY_HAVE_OSMESA
  if (name == "osmesa") return make_osmesa_backend();
#endif
#ifdef FREEWAY_HAVE_EGL
  if (name == "egl") return make_egl_backend();
#endif
  return nullptr;
}

std::string built_list() {
  std::string s;
  for (const char* const* b = kBuilt; *b; ++b) s += (s.empty() ? "" : ", ") + std::string(*b);
  return s.empty() ? "none" : s;
}

}  // namespace

#ifndef FREEWAY_HAVE_OSMESA
std::unique_ptr<GlBackend> make_osmesa_backend() {
  return nullptr;
}
#endif
#ifndef FREEWAY_HAVE_EGL
std::unique_ptr<GlBackend> make_egl_backend() {
  return nullptr;
}
#endif

const char* const* built_backends() {
  return kBuilt;
}

std::unique_ptr<GlBackend> open_backend(const std::string& choice, int width, int height) {
  std::string want = choice;
  std::string source = "render backend";
  if (want.empty() || want == "auto") {
    const char* env = std::getenv("FREEWAY_GL");
    want = env && *env ? env : "auto";
    source = "FREEWAY_GL";
  }
  std::vector<std::string> tries;
  if (want == "auto") {
    for (const char* const* b = kBuilt; *b; ++b) tries.emplace_back(*b);
  } else if (want == "osmesa" || want == "egl") {
    tries.push_back(want);
  } else {
    throw std::runtime_error(source + ": unknown OpenGL backend \"" + want + "\"; expected egl or osmesa");
  }
  std::string why;
  for (const std::string& name : tries) {
    std::unique_ptr<GlBackend> b = make(name);
    if (!b) {
      why += (why.empty() ? "" : "; ") + name + " is not built (built: " + built_list() + ")";
      continue;
    }
    if (b->make_current(width, height)) return b;
    why += (why.empty() ? "" : "; ") + b->name() + ": " + b->error();
  }
  throw std::runtime_error("cannot create an OpenGL context: " + (why.empty() ? "no backend built" : why));
}

}  // namespace freeway::render::detail
