#pragma once
// The OpenGL entry points the renderer uses, resolved at run time through the backend.
// GL_GLEXT_PROTOTYPES only supplies declarations for decltype(); nothing links to them.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>

#include "gl_backend.hpp"

// clang-format off
#define FREEWAY_GL_FUNCTIONS(X) \
  X(glGetString) X(glGetIntegerv) X(glGetError) X(glViewport) \
  X(glClearColor) X(glClear) X(glClearStencil) X(glEnable) \
  X(glDisable) X(glBlendFuncSeparate) X(glColorMask) X(glStencilFunc) \
  X(glStencilOp) X(glStencilMask) X(glReadPixels) X(glPixelStorei) \
  X(glDrawArrays) X(glReadBuffer) X(glDrawBuffers) X(glGenFramebuffers) \
  X(glDeleteFramebuffers) X(glBindFramebuffer) X(glFramebufferRenderbuffer) X(glCheckFramebufferStatus) \
  X(glGenRenderbuffers) X(glDeleteRenderbuffers) X(glBindRenderbuffer) X(glRenderbufferStorage) \
  X(glRenderbufferStorageMultisample) X(glBlitFramebuffer) X(glGenBuffers) \
  X(glDeleteBuffers) X(glBindBuffer) X(glBufferData) X(glGenVertexArrays) \
  X(glDeleteVertexArrays) X(glBindVertexArray) X(glEnableVertexAttribArray) X(glVertexAttribPointer) \
  X(glCreateShader) X(glShaderSource) X(glCompileShader) X(glGetShaderiv) \
  X(glGetShaderInfoLog) X(glDeleteShader) X(glCreateProgram) X(glAttachShader) \
  X(glBindAttribLocation) X(glBindFragDataLocation) X(glLinkProgram) X(glGetProgramiv) \
  X(glGetProgramInfoLog) X(glUseProgram) X(glDeleteProgram) X(glGetUniformLocation) \
  X(glUniform2f) X(glUniform1i) X(glGenTextures) X(glDeleteTextures) \
  X(glBindTexture) X(glTexImage2DMultisample) X(glGetTexLevelParameteriv) X(glFramebufferTexture2D)
// clang-format on

namespace freeway::render::detail {

struct GlApi {
#define FREEWAY_GL_MEMBER(name) decltype(&::name) name = nullptr;
  FREEWAY_GL_FUNCTIONS(FREEWAY_GL_MEMBER)
#undef FREEWAY_GL_MEMBER

  /// Resolves every entry point; returns the names that are missing (empty: all found).
  std::string load(const GlBackend& backend) {
    std::string missing;
#define FREEWAY_GL_LOAD(name)                                           \
  name = reinterpret_cast<decltype(name)>(backend.proc_address(#name)); \
  if (!name) missing += std::string(missing.empty() ? "" : ", ") + #name;
    FREEWAY_GL_FUNCTIONS(FREEWAY_GL_LOAD)
#undef FREEWAY_GL_LOAD
    return missing;
  }
};

}  // namespace freeway::render::detail
