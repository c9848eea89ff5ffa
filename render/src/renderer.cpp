#include "freeway/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "compose.hpp"
#include "gl_api.hpp"
#include "gl_backend.hpp"
#include "outlines.hpp"

namespace freeway::render {

using detail::Canvas;
using detail::DrawCmd;
using detail::GlApi;
using detail::Pass;
using detail::Vertex;

namespace {

const char* kVertexShader = R"(
in vec2 a_pos;
in vec4 a_color;
uniform vec2 u_size;
flat out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, 1.0 - a_pos.y / u_size.y * 2.0, 0.0, 1.0);
}
)";

const char* kFragmentShader = R"(
flat in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

// The MSAA resolve (after kVertexShader): each pixel the average of its samples, summed in
// order from zero and scaled by 1 / n, as Mesa's blit does it. One draw resolves every
// rectangle of a frame, where a blit per rectangle costs a flush of llvmpipe's threads each.
const char* kResolveFragmentShader = R"(
uniform sampler2DMS u_samples;
out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 sum = vec4(0.0);
  for (int i = 0; i < SAMPLES; ++i) sum += texelFetch(u_samples, p, i);
  o_color = sum * (1.0 / float(SAMPLES));
}
)";

/// "major.minor" at the start of a version string (after any "OpenGL ES " prefix).
bool parse_version(const char* s, int& major, int& minor) {
  if (!s) return false;
  const char* p = s;
  while (*p && (*p < '0' || *p > '9')) ++p;
  return std::sscanf(p, "%d.%d", &major, &minor) == 2;
}

/// A run of a canvas's vertices [v0, v1) and commands [c0, c1) (their first vertex
/// counted from v0), kept to tell whether a later canvas has the same run.
struct KeptPart {
  std::vector<Vertex> vertices;
  std::vector<DrawCmd> commands;

  bool same(const Canvas& c, std::size_t v0, std::size_t v1, std::size_t c0, std::size_t c1) const {
    const std::size_t nv = v1 - v0, nc = c1 - c0;
    if (nv != vertices.size() || nc != commands.size()) return false;
    if (nv && std::memcmp(c.vertices().data() + v0, vertices.data(), nv * sizeof(Vertex)) != 0) return false;
    for (std::size_t i = 0; i < nc; ++i) {
      const DrawCmd& a = c.commands()[c0 + i];
      const DrawCmd& b = commands[i];
      if (a.pass != b.pass || a.blend != b.blend || a.lines != b.lines || a.first - v0 != b.first || a.count != b.count)
        return false;
    }
    return true;
  }

  void keep(const Canvas& c, std::size_t v0, std::size_t v1, std::size_t c0, std::size_t c1) {
    vertices.assign(c.vertices().begin() + std::ptrdiff_t(v0), c.vertices().begin() + std::ptrdiff_t(v1));
    commands.assign(c.commands().begin() + std::ptrdiff_t(c0), c.commands().begin() + std::ptrdiff_t(c1));
    for (DrawCmd& cmd : commands) cmd.first -= v0;
  }
};

}  // namespace

struct Renderer::Impl {
  RenderOptions opt;
  std::unique_ptr<detail::GlBackend> backend;
  GlApi gl;
  GLuint ms_fbo = 0, ms_color = 0, ms_depth_stencil = 0;  // multisampled target (samples > 1), a texture
  GLuint fbo = 0, color = 0, depth_stencil = 0;           // single-sample target / resolve
  GLuint cache_fbo = 0, cache_color = 0;                  // static layers (target's samples)
  bool cache_valid = false;
  // The follow view's static layers, on an image kScroll pixels wider and taller than the
  // frame (target's samples): the camera moves by whole pixels, and while the frame stays
  // within the image each frame is a copy of its part plus the dynamic layers. The
  // image's position is the camera's rounded down to multiples of kScroll, so the same
  // camera always gives the same image, kept or redrawn.
  static constexpr int kScroll = 256;
  // The scroll image, and (with MSAA) its resolved pixels: a frame is those, but for
  // the tiles the dynamic layers cover, drawn over the samples and resolved.
  GLuint scroll_fbo = 0, scroll_color = 0, scroll_depth_stencil = 0;  // colour: a texture with MSAA
  GLuint resolved_fbo = 0, resolved_color = 0;
  // The follow view's fixed part (Canvas::begin_fixed, the inset's backdrop): drawn on a
  // frame-sized target of the frame's samples (sharing its depth and stencil) whenever it
  // changes, and resolved there. A frame copies its samples where the layers over it are
  // drawn, its resolved pixels where only panels are, its pixels everywhere else.
  GLuint fixed_fbo = 0, fixed_color = 0;                    // colour: a texture with MSAA
  GLuint fixed_resolved_fbo = 0, fixed_resolved_color = 0;  // samples > 1
  bool fixed_valid = false;
  KeptPart kept_fixed;
  Box fixed_rect{};
  std::vector<std::uint8_t> fixed_pixels;  // the rectangle's resolved pixels, RGB rows down
  bool can_scroll = false;                 // the image fits the OpenGL limits
  bool scroll_valid = false;
  std::vector<std::uint8_t> scroll_pixels;  // the scroll image's resolved pixels, RGB rows top to bottom
  // Tiles (kTile x kTile pixels, rows top to bottom) the dynamic layers covered in the
  // previous frame and in this one. While the cache holds, only these are restored
  // from the cache and resolved; everywhere else the frame equals the static layers.
  static constexpr int kTile = 32;
  int tiles_x = 0, tiles_y = 0;
  std::vector<char> dirty_prev, dirty_cur, dirty_both, done, panel_tiles;
  // The static top (the legend, Canvas::begin_static_top) is drawn over the dynamic
  // layers: while it stays the same and they stay off its tiles, the frame there is
  // the cache's static layers plus the top, so those tiles are left alone.
  std::vector<char> top_prev, top_cur, restore;
  KeptPart kept_static, kept_top;  // the last frame's static part and static top
  Rgba cached_background{};
  GLuint program = 0, vao = 0, vbo = 0;
  GLint u_size = -1;
  // The resolve (samples > 1): its program, its quads' buffer, the uniforms.
  GLuint resolve_program = 0, resolve_vao = 0, resolve_vbo = 0;
  GLint resolve_size = -1;
  std::vector<Vertex> resolve_quads;
  int samples = 1;
  std::string description;
  Canvas canvas;
  // The outlines of the last scenario's obstacle union, and what they were made from.
  std::vector<std::vector<Vec2>> outlines;
  std::uint64_t outlines_of = 0;
  bool outlines_valid = false;

  const std::vector<std::vector<Vec2>>& outlines_for(const Scenario* s) {
    static const std::vector<std::vector<Vec2>> none;
    if (!s) return none;
    const std::uint64_t key = detail::obstacles_fingerprint(*s);
    if (!outlines_valid || key != outlines_of) {
      outlines = detail::obstacle_outlines(*s);
      outlines_of = key;
      outlines_valid = true;
    }
    return outlines;
  }

  explicit Impl(const RenderOptions& o) : opt(o) {
    if (opt.width < 1 || opt.height < 1) {
      throw RenderError("invalid image size " + std::to_string(opt.width) + "x" + std::to_string(opt.height));
    }
    try {
      backend = detail::open_backend(opt.gl, opt.width, opt.height);
    } catch (const std::exception& e) {
      throw RenderError(e.what());
    }
    if (const std::string missing = gl.load(*backend); !missing.empty()) {
      throw RenderError("OpenGL entry points missing: " + missing);
    }
    int major = 0, minor = 0;
    const char* version = reinterpret_cast<const char*>(gl.glGetString(GL_VERSION));
    if (!parse_version(version, major, minor) || major * 10 + minor < 32) {
      throw RenderError(std::string("OpenGL 3.2 or later needed, got ") + (version ? version : "none"));
    }
    const char* renderer = reinterpret_cast<const char*>(gl.glGetString(GL_RENDERER));
    build_program();
    build_targets();
    build_resolve();
    description = backend->name() + ", OpenGL " + version + ", " + (renderer ? renderer : "?") + ", " +
                  (samples > 1 ? std::to_string(samples) + "x MSAA" : "no MSAA");
  }

  ~Impl() {
    if (!backend->make_current(opt.width, opt.height)) return;
    for (GLuint p : {program, resolve_program}) {
      if (p) gl.glDeleteProgram(p);
    }
    const GLuint buffers[] = {vbo, resolve_vbo}, arrays[] = {vao, resolve_vao};
    gl.glDeleteBuffers(2, buffers);
    gl.glDeleteVertexArrays(2, arrays);
    const GLuint fbos[] = {ms_fbo, fbo, cache_fbo, scroll_fbo, resolved_fbo, fixed_fbo, fixed_resolved_fbo};
    const GLuint rbs[] = {ms_depth_stencil,     color,          depth_stencil,       cache_color,
                          scroll_depth_stencil, resolved_color, fixed_resolved_color};
    gl.glDeleteFramebuffers(7, fbos);
    gl.glDeleteRenderbuffers(7, rbs);
    // Colour with MSAA is a texture (the resolve reads it), else a renderbuffer.
    for (GLuint t : {ms_color, scroll_color, fixed_color}) {
      if (!t) continue;
      samples > 1 ? gl.glDeleteTextures(1, &t) : gl.glDeleteRenderbuffers(1, &t);
    }
  }

  GLuint compile(GLenum type, const std::string& source) {
    const GLuint s = gl.glCreateShader(type);
    const char* src = source.c_str();
    gl.glShaderSource(s, 1, &src, nullptr);
    gl.glCompileShader(s);
    GLint ok = 0;
    gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.glGetShaderInfoLog(s, sizeof log, nullptr, log);
      gl.glDeleteShader(s);
      throw RenderError(std::string("shader compilation failed: ") + log);
    }
    return s;
  }

  /// Links a program from vertex and fragment shader sources (after `header`); attribute
  /// 0 is a_pos, 1 a_color when used.
  GLuint link(const std::string& header, const char* vertex, const char* fragment) {
    const GLuint vs = compile(GL_VERTEX_SHADER, header + vertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, header + fragment);
    const GLuint p = gl.glCreateProgram();
    gl.glAttachShader(p, vs);
    gl.glAttachShader(p, fs);
    gl.glBindAttribLocation(p, 0, "a_pos");
    gl.glBindAttribLocation(p, 1, "a_color");
    gl.glBindFragDataLocation(p, 0, "o_color");
    gl.glLinkProgram(p);
    gl.glDeleteShader(vs);
    gl.glDeleteShader(fs);
    GLint ok = 0;
    gl.glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.glGetProgramInfoLog(p, sizeof log, nullptr, log);
      gl.glDeleteProgram(p);
      throw RenderError(std::string("shader link failed: ") + log);
    }
    return p;
  }

  /// A vertex array over a new buffer of Vertex: a_pos, and a_color when `colors`.
  void vertex_array(GLuint& array, GLuint& buffer, bool colors) {
    gl.glGenVertexArrays(1, &array);
    gl.glBindVertexArray(array);
    gl.glGenBuffers(1, &buffer);
    gl.glBindBuffer(GL_ARRAY_BUFFER, buffer);
    gl.glEnableVertexAttribArray(0);
    gl.glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                             reinterpret_cast<const void*>(offsetof(Vertex, x)));
    if (colors) {
      gl.glEnableVertexAttribArray(1);
      gl.glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                               reinterpret_cast<const void*>(offsetof(Vertex, r)));
    }
  }

  void build_program() {
    int major = 0, minor = 0;
    const char* glsl = reinterpret_cast<const char*>(gl.glGetString(GL_SHADING_LANGUAGE_VERSION));
    parse_version(glsl, major, minor);
    // 1.50 for the resolve's multisampled texture.
    glsl_header = major * 100 + minor >= 330 ? "#version 330 core\n" : "#version 150\n";
    program = link(glsl_header, kVertexShader, kFragmentShader);
    u_size = gl.glGetUniformLocation(program, "u_size");
    vertex_array(vao, vbo, true);
  }

  std::string glsl_header;

  /// The resolve's program for the target's sample count (known after build_targets).
  void build_resolve() {
    if (samples < 2) return;
    resolve_program =
        link(glsl_header + "#define SAMPLES " + std::to_string(samples) + "\n", kVertexShader, kResolveFragmentShader);
    resolve_size = gl.glGetUniformLocation(resolve_program, "u_size");
    gl.glUseProgram(resolve_program);
    gl.glUniform1i(gl.glGetUniformLocation(resolve_program, "u_samples"), 0);
    vertex_array(resolve_vao, resolve_vbo, false);
    gl.glUseProgram(program);
    gl.glBindVertexArray(vao);
    gl.glBindBuffer(GL_ARRAY_BUFFER, vbo);
  }

  GLuint renderbuffer(int n, GLenum format, int margin = 0) {
    GLuint rb = 0;
    gl.glGenRenderbuffers(1, &rb);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, rb);
    const int w = opt.width + margin, h = opt.height + margin;
    if (n > 1) {
      gl.glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, format, w, h);
    } else {
      gl.glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    }
    return rb;
  }

  void check_complete(const char* what) {
    const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "%s framebuffer incomplete (status 0x%04x)", what, status);
      throw RenderError(buf);
    }
  }

  /// Marks in `tiles` (cleared first unless `add`) the tiles that every primitive of commands
  /// [from, to) may touch: those its bounding box meets (padded for anti-aliasing) that no
  /// edge of the primitive separates from it, so a long thin line marks only the tiles
  /// along it.
  void mark_tiles(const Canvas& c, std::size_t from, std::size_t to, std::vector<char>& tiles, bool add = false) {
    if (!add) std::fill(tiles.begin(), tiles.end(), 0);
    constexpr double pad = 2.0;
    const auto& v = c.vertices();
    Vec2 p[3];
    for (std::size_t i = from; i < to; ++i) {
      const DrawCmd& cmd = c.commands()[i];
      const std::size_t n = cmd.lines ? 2 : 3;
      for (std::size_t k = cmd.first; k + n <= cmd.first + cmd.count; k += n) {
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (std::size_t j = 0; j < n; ++j) {
          p[j] = {v[k + j].x, v[k + j].y};
          x0 = std::min(x0, p[j].x);
          x1 = std::max(x1, p[j].x);
          y0 = std::min(y0, p[j].y);
          y1 = std::max(y1, p[j].y);
        }
        if (x1 + pad < 0 || y1 + pad < 0 || x0 - pad > opt.width || y0 - pad > opt.height) continue;
        const int tx0 = std::clamp(int(std::floor((x0 - pad) / kTile)), 0, tiles_x - 1);
        const int tx1 = std::clamp(int(std::floor((x1 + pad) / kTile)), 0, tiles_x - 1);
        const int ty0 = std::clamp(int(std::floor((y0 - pad) / kTile)), 0, tiles_y - 1);
        const int ty1 = std::clamp(int(std::floor((y1 + pad) / kTile)), 0, tiles_y - 1);
        const bool small = tx1 - tx0 <= 1 && ty1 - ty0 <= 1;
        for (int ty = ty0; ty <= ty1; ++ty) {
          for (int tx = tx0; tx <= tx1; ++tx) {
            char& d = tiles[std::size_t(ty) * tiles_x + tx];
            if (d) continue;
            if (small ||
                touches(p, n, tx * kTile - pad, ty * kTile - pad, (tx + 1) * kTile + pad, (ty + 1) * kTile + pad)) {
              d = 1;
            }
          }
        }
      }
    }
  }

  /// False only when an edge of the triangle (n = 3) or the line of the one-pixel
  /// segment (n = 2) has the whole box [x0, x1] x [y0, y1] strictly on its far side.
  static bool touches(const Vec2* p, std::size_t n, double x0, double y0, double x1, double y1) {
    const Vec2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    auto separated = [&](Vec2 a, Vec2 b, double side, double margin) {
      // side: +1/-1 for the half-plane of the primitive (0: both sides, a line).
      const Vec2 nrm = perp(b - a);
      const double len = norm(nrm);
      if (len == 0.0) return false;
      bool all_pos = true, all_neg = true;
      for (const Vec2& q : corners) {
        const double s = dot(nrm, q - a) / len;
        all_pos = all_pos && s > margin;
        all_neg = all_neg && s < -margin;
      }
      return side > 0 ? all_neg : side < 0 ? all_pos : (all_pos || all_neg);
    };
    if (n == 2) return !separated(p[0], p[1], 0.0, 1.0);
    for (int e = 0; e < 3; ++e) {
      const Vec2 a = p[e], b = p[(e + 1) % 3], c = p[(e + 2) % 3];
      const double side = cross(b - a, c - a);
      if (side != 0.0 && separated(a, b, side, 0.0)) return false;
    }
    return true;
  }

  /// A rectangle of whole tiles in pixels, rows top to bottom: [x0, x1) x [top, bottom).
  struct TileRect {
    int x0, x1, top, bottom;
  };

  std::vector<TileRect> rects;

  /// The marked tiles as rectangles: runs of marked tiles along a row, merged with the
  /// rows below while they match; clipped to the image.
  std::vector<TileRect>& tile_rects(const std::vector<char>& tiles) {
    rects.clear();
    done.assign(tiles.size(), 0);
    for (int ty = 0; ty < tiles_y; ++ty) {
      for (int tx = 0; tx < tiles_x; ++tx) {
        const std::size_t i = std::size_t(ty) * tiles_x + tx;
        if (!tiles[i] || done[i]) continue;
        int tx1 = tx;
        while (tx1 + 1 < tiles_x && tiles[i + (tx1 + 1 - tx)] && !done[i + (tx1 + 1 - tx)]) ++tx1;
        int ty1 = ty;
        auto row_matches = [&](int row) {
          for (int x = tx; x <= tx1; ++x) {
            const std::size_t j = std::size_t(row) * tiles_x + x;
            if (!tiles[j] || done[j]) return false;
          }
          return true;
        };
        while (ty1 + 1 < tiles_y && row_matches(ty1 + 1)) ++ty1;
        for (int y = ty; y <= ty1; ++y)
          for (int x = tx; x <= tx1; ++x) done[std::size_t(y) * tiles_x + x] = 1;
        rects.push_back(
            {tx * kTile, std::min(opt.width, (tx1 + 1) * kTile), ty * kTile, std::min(opt.height, (ty1 + 1) * kTile)});
      }
    }
    return rects;
  }

  /// Copies the marked tiles (within `clip` when given) from one framebuffer to another of
  /// the same sample count; the source may be `margin` pixels larger each way, its part
  /// from (dx, dy) (rows down) copied.
  void copy_tiles(GLuint from, GLuint to, const std::vector<char>& tiles, int margin = 0, int dx = 0, int dy = 0,
                  const TileRect* clip = nullptr) {
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    const int from_height = opt.height + margin;
    for (TileRect r : tile_rects(tiles)) {
      if (clip) {
        r = {std::max(r.x0, clip->x0), std::min(r.x1, clip->x1), std::max(r.top, clip->top),
             std::min(r.bottom, clip->bottom)};
        if (r.x0 >= r.x1 || r.top >= r.bottom) continue;
      }
      const int gy0 = opt.height - r.bottom, gy1 = opt.height - r.top;  // GL rows go up
      gl.glBlitFramebuffer(r.x0 + dx, from_height - r.bottom - dy, r.x1 + dx, from_height - r.top - dy, r.x0, gy0, r.x1,
                           gy1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
  }

  /// A multisampled colour texture of the frame's size plus `margin` each way, attached
  /// to the bound framebuffer; its sample count is what the driver gave.
  GLuint multisampled_color(int n, int margin, int& got) {
    GLuint t = 0;
    gl.glGenTextures(1, &t);
    gl.glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, t);
    gl.glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, n, GL_RGBA8, opt.width + margin, opt.height + margin,
                               GL_TRUE);
    gl.glGetTexLevelParameteriv(GL_TEXTURE_2D_MULTISAMPLE, 0, GL_TEXTURE_SAMPLES, &got);
    gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE, t, 0);
    return t;
  }

  /// Resolves multisampled texture `from` (the frame's size plus `margin` each way) into
  /// framebuffer `to` of the same size, in the rectangles `rs` (rows top to bottom), in one
  /// draw. Leaves the frame's program and vertex array bound and blending off.
  void resolve(GLuint from, GLuint to, const std::vector<TileRect>& rs, int margin = 0) {
    if (rs.empty()) return;
    resolve_quads.clear();
    for (const TileRect& r : rs) {
      const float x0 = float(r.x0), x1 = float(r.x1), y0 = float(r.top), y1 = float(r.bottom);
      for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}}) {
        resolve_quads.push_back({x, y, 0, 0, 0, 0});
      }
    }
    gl.glBindFramebuffer(GL_FRAMEBUFFER, to);
    gl.glViewport(0, 0, opt.width + margin, opt.height + margin);
    gl.glDisable(GL_STENCIL_TEST);
    gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    if (blending) gl.glDisable(GL_BLEND);
    blending = false;
    gl.glUseProgram(resolve_program);
    gl.glUniform2f(resolve_size, float(opt.width + margin), float(opt.height + margin));
    gl.glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, from);
    gl.glBindVertexArray(resolve_vao);
    gl.glBindBuffer(GL_ARRAY_BUFFER, resolve_vbo);
    gl.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(resolve_quads.size() * sizeof(Vertex)), resolve_quads.data(),
                    GL_STREAM_DRAW);
    gl.glDrawArrays(GL_TRIANGLES, 0, GLsizei(resolve_quads.size()));
    gl.glUseProgram(program);
    gl.glBindVertexArray(vao);
    gl.glBindBuffer(GL_ARRAY_BUFFER, vbo);
  }

  /// Resolves the marked tiles of the multisampled target into the single-sample one.
  void resolve_tiles(const std::vector<char>& tiles) { resolve(ms_color, fbo, tile_rects(tiles)); }

  /// Resolves the whole multisampled target (`margin` pixels larger than the frame each way).
  void resolve_all(GLuint from, GLuint to, int margin = 0) {
    rects.assign(1, TileRect{0, opt.width + margin, 0, opt.height + margin});
    resolve(from, to, rects, margin);
  }

  void build_targets() {
    GLint max_size = 0, max_samples = 0;
    gl.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    gl.glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (opt.width > max_size || opt.height > max_size) {
      throw RenderError("image size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                        " exceeds the OpenGL limit " + std::to_string(max_size));
    }
    const int want = std::clamp(opt.samples, 1, std::max(1, int(max_samples)));
    can_scroll = opt.width + kScroll <= max_size && opt.height + kScroll <= max_size;

    // Single-sample target: the resolve destination, or the render target without MSAA.
    gl.glGenFramebuffers(1, &fbo);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    color = renderbuffer(1, GL_RGBA8);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    if (want == 1) {
      depth_stencil = renderbuffer(1, GL_DEPTH24_STENCIL8);
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_stencil);
    }
    check_complete("single-sample");

    if (want > 1) {
      gl.glGenFramebuffers(1, &ms_fbo);
      gl.glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
      GLint got = 0;
      ms_color = multisampled_color(want, 0, got);
      ms_depth_stencil = renderbuffer(got, GL_DEPTH24_STENCIL8);
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, ms_depth_stencil);
      check_complete("multisampled");
      samples = std::max(1, int(got));
    }
    tiles_x = (opt.width + kTile - 1) / kTile;
    tiles_y = (opt.height + kTile - 1) / kTile;
    dirty_prev.assign(std::size_t(tiles_x) * tiles_y, 0);
    dirty_cur = dirty_both = top_prev = top_cur = restore = panel_tiles = dirty_prev;
    if (opt.cache_static) {
      gl.glGenFramebuffers(1, &cache_fbo);
      gl.glBindFramebuffer(GL_FRAMEBUFFER, cache_fbo);
      cache_color = renderbuffer(want, GL_RGBA8);
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, cache_color);
      check_complete("cache");
    }
    if (GLenum err = gl.glGetError(); err != GL_NO_ERROR) {
      throw RenderError("OpenGL error " + std::to_string(err) + " while creating framebuffers");
    }
  }

  void set_pass(Pass p) {
    switch (p) {
      case Pass::color:
        gl.glDisable(GL_STENCIL_TEST);
        gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        break;
      case Pass::stencil_mark:
        gl.glEnable(GL_STENCIL_TEST);
        gl.glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        gl.glStencilMask(1);
        gl.glStencilFunc(GL_ALWAYS, 0, 1);
        gl.glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
        break;
      case Pass::stencil_cover:
        gl.glEnable(GL_STENCIL_TEST);
        gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        gl.glStencilMask(1);
        gl.glStencilFunc(GL_NOTEQUAL, 0, 1);
        gl.glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
        break;
    }
  }

  bool blending = true;
  bool stencil_dirty = true;
  bool scroll_stencil_dirty = true;    // the scroll image's own depth and stencil
  std::vector<std::uint8_t> readback;  // RGBA rows, bottom first
  std::vector<std::uint8_t> frame;     // the last frame: RGB rows, top to bottom
  bool frame_valid = false;

  /// Replays commands [from, to).
  void run(const Canvas& c, std::size_t from, std::size_t to) {
    const auto& cmds = c.commands();
    for (std::size_t i = from; i < to; ++i) {
      const DrawCmd& cmd = cmds[i];
      if (cmd.count == 0) continue;
      set_pass(cmd.pass);
      if (cmd.blend != blending) {
        blending = cmd.blend;
        blending ? gl.glEnable(GL_BLEND) : gl.glDisable(GL_BLEND);
      }
      gl.glDrawArrays(cmd.lines ? GL_LINES : GL_TRIANGLES, GLint(cmd.first), GLsizei(cmd.count));
    }
  }

  /// Copies colour from one framebuffer to another of the same size and sample count.
  void copy(GLuint from, GLuint to) {
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    gl.glBlitFramebuffer(0, 0, opt.width, opt.height, 0, 0, opt.width, opt.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }

  /// True when the static part of `c` is exactly what the cache holds.
  bool same_static(const Canvas& c) const {
    return c.background() == cached_background && kept_static.same(c, 0, c.static_vertices(), 0, c.static_commands());
  }

  /// True when the static top of `c` is the one of the last frame drawn.
  bool same_top(const Canvas& c) const {
    return kept_top.same(c, c.top_vertices(), c.vertices().size(), c.top_commands(), c.commands().size());
  }

  /// Keeps the static top of `c` (what same_top compares with).
  void keep_top(const Canvas& c) {
    kept_top.keep(c, c.top_vertices(), c.vertices().size(), c.top_commands(), c.commands().size());
  }

  /// Draws `c` and reads the frame into `out`. camera_moves: the static layers move with
  /// the camera (follow view), so they are kept only once a frame repeats the previous
  /// frame's (the robot waiting): copying them into the cache costs a full-frame blit.
  /// Makes the context current and uploads `c`'s vertices, with the state every draw starts from.
  void begin_frame(const Canvas& c) {
    if (!backend->make_current(opt.width, opt.height)) {
      throw RenderError("cannot make the OpenGL context current: " + backend->error());
    }
    gl.glDisable(GL_DEPTH_TEST);
    gl.glDisable(GL_CULL_FACE);
    gl.glEnable(GL_BLEND);
    gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.glUseProgram(program);
    gl.glBindVertexArray(vao);
    gl.glBindBuffer(GL_ARRAY_BUFFER, vbo);
    const auto& v = c.vertices();
    gl.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(Vertex)), v.data(), GL_STREAM_DRAW);
    blending = true;
  }

  /// Binds framebuffer `f` of `margin` pixels more than the frame each way for drawing.
  void bind_target(GLuint f, int margin) {
    gl.glBindFramebuffer(GL_FRAMEBUFFER, f);
    gl.glViewport(0, 0, opt.width + margin, opt.height + margin);
    gl.glUniform2f(u_size, float(opt.width + margin), float(opt.height + margin));
  }

  /// Keeps the static part of `c` (what same_static compares with).
  void keep_static(const Canvas& c) {
    kept_static.keep(c, 0, c.static_vertices(), 0, c.static_commands());
    cached_background = c.background();
  }

  /// Clears the frame's depth and stencil (shared by the fixed part's target) the first
  /// time: every draw leaves the stencil zero (see Canvas::stencil_fill).
  void clear_stencil_once() {
    if (!stencil_dirty) return;
    gl.glClearStencil(0);
    gl.glStencilMask(0xff);
    gl.glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    stencil_dirty = false;
  }

  /// True when the fixed part of `c` is exactly what fixed_fbo holds.
  bool same_fixed(const Canvas& c) const {
    return c.fixed_rect() == fixed_rect &&
           kept_fixed.same(c, c.fixed_vertices_begin(), c.fixed_vertices_end(), c.fixed_begin(), c.fixed_end());
  }

  /// Draws the fixed part of `c` on its frame-sized target (made on first use), resolves
  /// it and reads its rectangle `px` into fixed_pixels.
  void draw_fixed(const Canvas& c, const TileRect& px) {
    if (!fixed_fbo) {
      gl.glGenFramebuffers(1, &fixed_fbo);
      gl.glBindFramebuffer(GL_FRAMEBUFFER, fixed_fbo);
      if (samples > 1) {
        GLint got = 0;
        fixed_color = multisampled_color(samples, 0, got);
      } else {
        fixed_color = renderbuffer(1, GL_RGBA8);
        gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fixed_color);
      }
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                   samples > 1 ? ms_depth_stencil : depth_stencil);
      check_complete("fixed part");
      if (samples > 1) {
        gl.glGenFramebuffers(1, &fixed_resolved_fbo);
        gl.glBindFramebuffer(GL_FRAMEBUFFER, fixed_resolved_fbo);
        fixed_resolved_color = renderbuffer(1, GL_RGBA8);
        gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fixed_resolved_color);
        check_complete("resolved fixed part");
      } else {
        fixed_resolved_fbo = fixed_fbo;
      }
    }
    bind_target(fixed_fbo, 0);
    clear_stencil_once();
    run(c, c.fixed_begin(), c.fixed_end());
    set_pass(Pass::color);
    rects.assign(1, px);
    if (samples > 1) resolve(fixed_color, fixed_resolved_fbo, rects);
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, fixed_resolved_fbo);
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    fixed_pixels.resize(std::size_t(px.x1 - px.x0) * std::size_t(px.bottom - px.top) * 3);
    read_rgb(px, opt.height, fixed_pixels.data(), std::size_t(px.x1 - px.x0) * 3);
    fixed_valid = true;
    kept_fixed.keep(c, c.fixed_vertices_begin(), c.fixed_vertices_end(), c.fixed_begin(), c.fixed_end());
    fixed_rect = c.fixed_rect();
  }

  /// Draws a follow-view frame: `c`'s static part was composed for the scroll image, of
  /// which the frame is the part from pixel (dx, dy) (top left, rows down).
  void draw_scrolled(const Canvas& c, Image& out, int dx, int dy) {
    begin_frame(c);
    if (!scroll_fbo) {
      gl.glGenFramebuffers(1, &scroll_fbo);
      gl.glBindFramebuffer(GL_FRAMEBUFFER, scroll_fbo);
      if (samples > 1) {
        GLint got = 0;
        scroll_color = multisampled_color(samples, kScroll, got);
      } else {
        scroll_color = renderbuffer(1, GL_RGBA8, kScroll);
        gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, scroll_color);
      }
      scroll_depth_stencil = renderbuffer(samples, GL_DEPTH24_STENCIL8, kScroll);
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, scroll_depth_stencil);
      check_complete("scroll");
      if (samples > 1) {
        gl.glGenFramebuffers(1, &resolved_fbo);
        gl.glBindFramebuffer(GL_FRAMEBUFFER, resolved_fbo);
        resolved_color = renderbuffer(1, GL_RGBA8, kScroll);
        gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolved_color);
        check_complete("resolved scroll");
      }
      scroll_valid = false;
    }
    cache_valid = false;  // the whole view's cache is not kept meanwhile
    const std::size_t split = c.static_commands(), panels = c.panel_commands(), end = c.commands().size();
    const int w = opt.width + kScroll, h = opt.height + kScroll;
    if (!(opt.cache_static && scroll_valid && same_static(c))) {
      bind_target(scroll_fbo, kScroll);
      const Rgba bg = c.background();
      gl.glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
      gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      // Its stencil is all zero after every draw (see Canvas::stencil_fill): cleared once.
      GLbitfield mask = GL_COLOR_BUFFER_BIT;
      if (scroll_stencil_dirty) {
        gl.glClearStencil(0);
        gl.glStencilMask(0xff);
        mask |= GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;
        scroll_stencil_dirty = false;
      }
      gl.glClear(mask);
      run(c, 0, split);
      set_pass(Pass::color);
      if (samples > 1) resolve_all(scroll_color, resolved_fbo, kScroll);
      // Its pixels, read once: a frame starts as a copy of its part.
      gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, samples > 1 ? resolved_fbo : scroll_fbo);
      gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
      gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
      scroll_pixels.resize(std::size_t(w) * h * 3);
      read_rgb({0, w, 0, h}, h, scroll_pixels.data(), std::size_t(w) * 3);
      scroll_valid = opt.cache_static;
      if (scroll_valid) keep_static(c);
    }
    // The fixed part (the inset's backdrop) drawn anew only when it changed; without the
    // cache it is drawn in place, with the layers around it.
    const bool has_fixed = opt.cache_static && c.fixed_begin() < c.fixed_end();
    const std::size_t fixed0 = has_fixed ? c.fixed_begin() : panels, fixed1 = has_fixed ? c.fixed_end() : panels;
    TileRect fixed_px{0, 0, 0, 0};
    if (has_fixed) {
      const Box& r = c.fixed_rect();
      fixed_px = {
          std::clamp(int(std::lround(r.min.x)), 0, opt.width), std::clamp(int(std::lround(r.max.x)), 0, opt.width),
          std::clamp(int(std::lround(r.min.y)), 0, opt.height), std::clamp(int(std::lround(r.max.y)), 0, opt.height)};
      if (!(fixed_valid && same_fixed(c))) draw_fixed(c, fixed_px);
    }
    // The scroll image's pixels go to the target only where the layers that move with the
    // robot (dirty_cur) and the panels (panel_tiles) are drawn, and only those tiles are
    // read back (restore). With MSAA, its samples go where the former are, which are
    // resolved there only, its resolved pixels where only panels are, and the panels are
    // drawn on the resolved frame. Over the fixed part's rectangle the same holds with
    // its samples and pixels instead, after the layers it covers.
    mark_tiles(c, split, fixed0, dirty_cur);
    mark_tiles(c, fixed1, panels, dirty_cur, true);
    mark_tiles(c, panels, end, panel_tiles);
    for (std::size_t i = 0; i < restore.size(); ++i) {
      restore[i] = dirty_cur[i] || panel_tiles[i];
      if (samples > 1) panel_tiles[i] = panel_tiles[i] && !dirty_cur[i];
    }
    const GLuint target = samples > 1 ? ms_fbo : fbo;
    if (samples > 1) {
      copy_tiles(resolved_fbo, fbo, panel_tiles, kScroll, dx, dy);
      if (has_fixed) copy_tiles(fixed_resolved_fbo, fbo, panel_tiles, 0, 0, 0, &fixed_px);
      copy_tiles(scroll_fbo, ms_fbo, dirty_cur, kScroll, dx, dy);
    } else {
      copy_tiles(scroll_fbo, fbo, restore, kScroll, dx, dy);
    }
    bind_target(target, 0);
    clear_stencil_once();
    run(c, split, fixed0);
    set_pass(Pass::color);
    if (has_fixed) {
      copy_tiles(fixed_fbo, target, samples > 1 ? dirty_cur : restore, 0, 0, 0, &fixed_px);
      bind_target(target, 0);
      run(c, fixed1, panels);
      set_pass(Pass::color);
    }
    if (samples > 1) {
      resolve_tiles(dirty_cur);
      bind_target(fbo, 0);
    }
    run(c, panels, end);
    set_pass(Pass::color);
    const std::size_t row = std::size_t(opt.width) * 3, image_row = std::size_t(opt.width + kScroll) * 3;
    frame.resize(row * opt.height);
    for (int y = 0; y < opt.height; ++y) {
      std::memcpy(frame.data() + std::size_t(y) * row,
                  scroll_pixels.data() + std::size_t(y + dy) * image_row + std::size_t(dx) * 3, row);
    }
    if (has_fixed) {
      const std::size_t fixed_row = std::size_t(fixed_px.x1 - fixed_px.x0) * 3;
      for (int y = fixed_px.top; y < fixed_px.bottom; ++y) {
        std::memcpy(frame.data() + std::size_t(y) * row + std::size_t(fixed_px.x0) * 3,
                    fixed_pixels.data() + std::size_t(y - fixed_px.top) * fixed_row, fixed_row);
      }
    }
    finish(out, &restore, false);  // the next frame starts from the scroll image again
  }

  void draw(const Canvas& c, Image& out, bool camera_moves) {
    begin_frame(c);
    const GLuint target = samples > 1 ? ms_fbo : fbo;
    bind_target(target, 0);
    scroll_valid = false;  // the cached static part below is not the scroll image's

    const std::size_t split = c.static_commands();
    const bool partial = opt.cache_static && cache_valid && same_static(c);
    const std::size_t top = c.top_commands(), end = c.commands().size();
    if (partial) {
      // The target holds the static layers plus last frame's dynamic ones, which lie
      // within dirty_prev, plus the static top: put the static pixels back there, draw,
      // and resolve only where something may have changed. The top's tiles are put back
      // and the top drawn again only when it changed or the dynamic layers meet them.
      mark_tiles(c, split, top, dirty_cur);
      const bool top_same = same_top(c);
      if (top_same) {
        top_cur = top_prev;
      } else {
        mark_tiles(c, top, end, top_cur);
      }
      bool redo_top = !top_same;
      for (std::size_t i = 0; i < top_cur.size() && !redo_top; ++i) {
        redo_top = top_cur[i] && (dirty_cur[i] || dirty_prev[i]);
      }
      for (std::size_t i = 0; i < restore.size(); ++i) {
        restore[i] = dirty_prev[i] || (redo_top && (top_prev[i] || top_cur[i]));
        dirty_both[i] = restore[i] || dirty_cur[i];
      }
      copy_tiles(cache_fbo, target, restore);
      gl.glBindFramebuffer(GL_FRAMEBUFFER, target);
      run(c, split, redo_top ? end : top);
      set_pass(Pass::color);
      if (samples > 1) resolve_tiles(dirty_both);
      std::swap(dirty_prev, dirty_cur);
      std::swap(top_prev, top_cur);
      if (!top_same) keep_top(c);
    } else {
      const Rgba bg = c.background();
      gl.glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
      gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      // The stencil is all zero after every frame (see Canvas::stencil_fill), so it
      // needs clearing only at the start.
      GLbitfield mask = GL_COLOR_BUFFER_BIT;
      if (stencil_dirty) {
        gl.glClearStencil(0);
        gl.glStencilMask(0xff);
        mask |= GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;
      }
      gl.glClear(mask);
      stencil_dirty = false;
      run(c, 0, split);
      if (opt.cache_static) {
        // cached_*: the static part of the last frame drawn, in the cache or not.
        cache_valid = !camera_moves || same_static(c);
        if (cache_valid) {
          copy(target, cache_fbo);
          gl.glBindFramebuffer(GL_FRAMEBUFFER, target);
          mark_tiles(c, split, top, dirty_prev);
          mark_tiles(c, top, end, top_prev);
          keep_top(c);
        }
        keep_static(c);
      }
      run(c, split, end);
      set_pass(Pass::color);
      if (samples > 1) resolve_all(ms_color, fbo);
    }
    // Only the tiles that may have changed are read back into the last frame's pixels
    // (the rest of the single-sample target is what it was).
    finish(out, partial && frame_valid ? &dirty_both : nullptr);
  }

  /// Reads the frame back into `frame` (only `tiles` when given, else all of it) and
  /// gives it to `out`: a copy when `keep` (a later frame may read only what changed),
  /// else the pixels themselves (swapped with out's).
  void finish(Image& out, const std::vector<char>* tiles, bool keep = true) {
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (tiles) {
      for (const TileRect& r : tile_rects(*tiles)) read_back(r);
    } else {
      read_back({0, opt.width, 0, opt.height});
    }
    if (GLenum err = gl.glGetError(); err != GL_NO_ERROR) {
      cache_valid = false;
      frame_valid = false;
      stencil_dirty = scroll_stencil_dirty = true;
      scroll_valid = false;
      fixed_valid = false;
      throw RenderError("OpenGL error " + std::to_string(err) + " while rendering");
    }
    out.width = opt.width;
    out.height = opt.height;
    if (keep) {
      out.pixels = frame;
    } else {
      std::swap(out.pixels, frame);
    }
    frame_valid = keep;
  }

  /// Reads the rectangle r of the single-sample target into `frame` (RGB rows top to bottom).
  void read_back(const TileRect& r) {
    frame.resize(std::size_t(opt.width) * opt.height * 3);
    read_rgb(r, opt.height, frame.data() + (std::size_t(r.top) * std::size_t(opt.width) + std::size_t(r.x0)) * 3,
             std::size_t(opt.width) * 3);
  }

  /// Reads the rectangle r (rows top to bottom) of the bound read framebuffer, `height`
  /// pixels high, as RGB rows top to bottom `stride` bytes apart from `out`.
  void read_rgb(const TileRect& r, int height, std::uint8_t* out, std::size_t stride) {
    const std::size_t w = std::size_t(r.x1 - r.x0), h = std::size_t(r.bottom - r.top);
    if (w == 0 || h == 0) return;
    // RGBA matches the framebuffer's format, so the read is a plain copy; dropping alpha
    // and reversing the rows (glReadPixels returns the bottom row first) is done here in
    // one pass, which is several times cheaper than letting GL convert to RGB.
    readback.resize(w * h * 4);
    gl.glReadPixels(r.x0, height - r.bottom, GLsizei(w), GLsizei(h), GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
    for (std::size_t y = 0; y < h; ++y) {
      const std::uint8_t* src = readback.data() + (h - 1 - y) * w * 4;
      std::uint8_t* dst = out + y * stride;
      // Four bytes per pixel written three apart: each store's fourth byte is
      // overwritten by the next pixel; the row's last pixel is copied exactly so nothing
      // is written past the rectangle.
      for (std::size_t x = 0; x + 1 < w; ++x) std::memcpy(dst + 3 * x, src + 4 * x, 4);
      std::memcpy(dst + 3 * (w - 1), src + 4 * (w - 1), 3);
    }
  }
};

Renderer::Renderer(int width, int height)
    : Renderer([&] {
        RenderOptions o;
        o.width = width;
        o.height = height;
        return o;
      }()) {}

const std::vector<std::string>& layer_names() {
  static const std::vector<std::string> names = {"obstacles", "cso",    "roadmap", "alternatives", "path",
                                                 "endpoints", "trail",  "robot",   "clearance",    "overlay",
                                                 "scale",     "legend", "inset"};
  return names;
}

std::optional<unsigned> parse_layers(std::string_view list) {
  if (list.empty()) return std::nullopt;
  unsigned bits = 0;
  for (std::size_t begin = 0; begin <= list.size();) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string_view item = list.substr(begin, end - begin);
    begin = end + 1;
    if (item == "auto") {
      bits |= layer_auto;
      continue;
    }
    const auto& names = layer_names();
    const auto it = std::find(names.begin(), names.end(), item);
    if (it == names.end()) return std::nullopt;
    bits |= 1u << unsigned(it - names.begin());
  }
  return bits;
}

std::vector<std::string> gl_backends() {
  std::vector<std::string> out;
  for (const char* const* b = detail::built_backends(); *b; ++b) out.emplace_back(*b);
  return out;
}

Renderer::Renderer(const RenderOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

Image Renderer::render(const FrameLayers& layers) {
  Image out;
  render_into(layers, out);
  return out;
}

void Renderer::render_into(const FrameLayers& layers, Image& out) {
  Canvas& c = impl_->canvas;
  const Camera cam = camera(layers);
  const bool moves = layers.follow && layers.robot_pose;
  const auto& outlines = impl_->outlines_for(layers.scenario);
  if (moves && impl_->can_scroll) {
    // The scroll image's top left at the camera's (whole) pixel position rounded down to
    // multiples of kScroll: the frame is its part from (dx, dy).
    constexpr int k = Impl::kScroll;
    Camera image = cam;
    image.width += k;
    image.height += k;
    const double qx = -cam.pixel_origin.x, qy = -cam.pixel_origin.y;
    image.pixel_origin = {-std::floor(qx / k) * k, -std::floor(qy / k) * k};
    const int dx = int(std::lround(qx + image.pixel_origin.x)), dy = int(std::lround(qy + image.pixel_origin.y));
    detail::compose(layers, impl_->opt, cam, outlines, c, &image);
    impl_->draw_scrolled(c, out, std::clamp(dx, 0, k - 1), std::clamp(dy, 0, k - 1));
    return;
  }
  detail::compose(layers, impl_->opt, cam, outlines, c);
  impl_->draw(c, out, moves);
}

int Renderer::width() const {
  return impl_->opt.width;
}
int Renderer::height() const {
  return impl_->opt.height;
}
int Renderer::samples() const {
  return impl_->samples;
}
const RenderOptions& Renderer::options() const {
  return impl_->opt;
}

Camera Renderer::camera(const FrameLayers& layers) const {
  const RenderOptions& o = impl_->opt;
  const Camera whole = fit_camera(frame_view(layers), o.width, o.height, o.margin_px);
  if (!layers.follow || !layers.robot_pose) return whole;
  const double u = std::max(0.5, std::min(o.width, o.height) / 720.0);
  const double size = layers.scenario ? 2.0 * layers.scenario->robot.radius() : 0.0;
  return follow_camera(whole, layers.robot_pose->position(), size, o.follow_px * u);
}

std::string Renderer::info() const {
  return impl_->description;
}

}  // namespace freeway::render
