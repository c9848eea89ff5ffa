#pragma once
// Triangle geometry for one frame, in pixel coordinates (origin top left, y down), plus
// the passes that draw it. No OpenGL here: the renderer uploads and replays it.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/render/palette.hpp"

namespace freeway::render::detail {

struct Vertex {
  float x, y;
  std::uint8_t r, g, b, a;
};
static_assert(sizeof(Vertex) == 12);

/// color: blend triangles into the colour buffer.
/// stencil_mark: invert the stencil bit under each triangle, colour untouched.
/// stencil_cover: blend where the stencil bit is set and clear it.
enum class Pass { color, stencil_mark, stencil_cover };

struct DrawCmd {
  Pass pass;
  bool blend;         ///< false when every vertex is opaque (blending off is faster)
  bool lines;         ///< GL_LINES of width 1 (else GL_TRIANGLES)
  std::size_t first;  ///< first vertex
  std::size_t count;  ///< vertices (a multiple of 3, or of 2 for lines)
};

class Canvas {
 public:
  /// Empties the canvas and sets the colour the frame starts with.
  void clear(Rgba background);
  Rgba background() const { return background_; }

  void triangle(Vec2 a, Vec2 b, Vec2 c, Rgba col);
  /// Quadrilateral a-b-c-d (convex, in order).
  void quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Rgba col);
  void rect(double x0, double y0, double x1, double y1, Rgba col);
  /// A convex polygon (a triangle fan).
  void convex(const std::vector<Vec2>& pts, Rgba col);
  /// The even-odd region of all rings together (any orientation, holes, non-convex).
  /// Rings whose bounding boxes meet no other ring's and that are convex are filled
  /// directly; the rest with the stencil (mark with GL_INVERT, then cover).
  void even_odd(const std::vector<std::vector<Vec2>>& rings, Rgba col);
  /// A segment drawn as a quad `width` pixels wide.
  void line(Vec2 a, Vec2 b, double width, Rgba col);
  /// A segment one pixel wide, drawn as a GL line (one primitive per segment, which
  /// the rasterizer handles much faster than a thin two-triangle quad).
  void hairline(Vec2 a, Vec2 b, Rgba col);
  /// Segments between consecutive points (and last to first when closed); with
  /// round_joins a disc covers every vertex (use for opaque colours only).
  void polyline(const std::vector<Vec2>& pts, double width, Rgba col, bool closed, bool round_joins);
  void disc(Vec2 c, double radius, Rgba col);
  /// A circle outline of the given stroke width.
  void circle(Vec2 c, double radius, double width, Rgba col);
  /// Text from stb_easy_font, top-left corner at (x, y), glyph pixels scaled by `scale`.
  void text(double x, double y, std::string_view s, double scale, Rgba col);
  /// Width of text() output in pixels.
  static double text_width(std::string_view s, double scale);
  /// Height of one text line (line advance) at scale 1, pixels.
  static constexpr double kLineHeight = 12.0;
  /// Height of capital letters at scale 1, pixels.
  static constexpr double kCapHeight = 7.0;

  /// Marks the end of the static part: what was added so far is the same from frame
  /// to frame of a run (world, obstacles, roadmap, path), what follows changes.
  void end_static();
  /// Vertices and commands of the static part (everything when end_static() was not called).
  std::size_t static_vertices() const { return static_set_ ? static_vertices_ : vertices_.size(); }
  std::size_t static_commands() const { return static_set_ ? static_commands_ : commands_.size(); }
  /// Marks the start of the static top: what follows (after end_static()) is again the
  /// same from frame to frame (the legend), but drawn over the changing layers.
  void begin_static_top();
  /// First vertex and command of the static top (the end when there is none).
  std::size_t top_vertices() const { return top_set_ ? top_vertices_ : vertices_.size(); }
  std::size_t top_commands() const { return top_set_ ? top_commands_ : commands_.size(); }
  /// Marks the start of the panels (after end_static(), before begin_static_top()): text
  /// and flat shapes fixed on screen, which the follow view draws on the resolved frame.
  void begin_panels();
  /// First command of the panels (the end when there are none).
  std::size_t panel_commands() const { return panels_set_ ? panel_commands_ : commands_.size(); }
  /// Marks the start of the fixed part (after end_static(), before begin_panels()): what
  /// follows until end_fixed() stays on the same pixels whatever the camera (the inset
  /// map's backdrop) and covers every pixel of `rect` (whole pixels, rows down) opaquely,
  /// so the pixels there do not depend on what was drawn before.
  void begin_fixed(const Box& rect);
  void end_fixed();
  /// Commands [fixed_begin(), fixed_end()) are the fixed part (empty when there is none).
  std::size_t fixed_begin() const { return fixed_set_ ? fixed_begin_ : fixed_end(); }
  std::size_t fixed_end() const { return fixed_set_ ? fixed_end_ : (panels_set_ ? panel_commands_ : commands_.size()); }
  /// The vertices of the fixed part: [fixed_vertices_begin(), fixed_vertices_end()).
  std::size_t fixed_vertices_begin() const { return fixed_set_ ? fixed_vertices_.first : 0; }
  std::size_t fixed_vertices_end() const { return fixed_set_ ? fixed_vertices_.second : 0; }
  const Box& fixed_rect() const { return fixed_rect_; }

  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<DrawCmd>& commands() const { return commands_; }

 private:
  void begin(Pass p, bool blend, bool lines = false);
  void stencil_fill(const std::vector<const std::vector<Vec2>*>& rings, Rgba col);
  void push(Vec2 p, Rgba c);

  std::vector<Vertex> vertices_;
  std::vector<DrawCmd> commands_;
  Rgba background_{};
  bool static_set_ = false, top_set_ = false, panels_set_ = false, fixed_set_ = false;
  std::size_t panel_commands_ = 0, fixed_begin_ = 0, fixed_end_ = 0;
  std::pair<std::size_t, std::size_t> fixed_vertices_{0, 0};
  Box fixed_rect_{};
  std::size_t static_vertices_ = 0, static_commands_ = 0;
  std::size_t top_vertices_ = 0, top_commands_ = 0;
};

}  // namespace freeway::render::detail
