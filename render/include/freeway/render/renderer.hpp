#pragma once
/// Off-screen, anti-aliased rendering of frames into RGB images.

#include <memory>
#include <stdexcept>
#include <string>

#include "freeway/render/frame.hpp"
#include "freeway/render/image.hpp"
#include "freeway/render/palette.hpp"

namespace freeway::render {

/// The renderer could not be set up (no OpenGL context, missing OpenGL features).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How frames look. Widths are pixels at 720 lines and scale with min(width, height).
struct RenderOptions {
  int width = 1280;                  ///< image width, pixels (>= 16)
  int height = 720;                  ///< image height, pixels (>= 16)
  int samples = 4;                   ///< MSAA samples (1: no anti-aliasing); clamped to what the GL offers
  Palette palette;                   ///< all colours
  bool names = true;                 ///< draw obstacle names
  bool legend = true;                ///< draw the legend (bottom right)
  double margin_px = 16.0;           ///< free border around the world bounds, pixels
  double clearance_reference = 0.5;  ///< clearance (m) at which the witness turns green
  /// Keep the pixels of the layers that rarely change (world, C-obstacles, obstacles,
  /// roadmap, alternatives, path, names) and redraw only the rest while their geometry
  /// stays identical to the previous frame's. The image is the same either way.
  bool cache_static = true;
};

/// Draws FrameLayers with OpenGL into an off-screen multisampled framebuffer and reads
/// the result back. Owns its OpenGL context (software rendering through OSMesa); use one
/// Renderer from one thread at a time. Construction throws RenderError when no context
/// can be made.
class Renderer {
 public:
  /// A renderer for width x height images with the default options.
  Renderer(int width, int height);
  /// A renderer with the given options (default: 1280 x 720, 4x MSAA).
  explicit Renderer(const RenderOptions& options = {});
  /// Releases the OpenGL context and its framebuffers.
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders one frame (rows top to bottom).
  Image render(const FrameLayers& layers);
  /// Renders into `out`, reusing its storage (resized to width x height).
  void render_into(const FrameLayers& layers, Image& out);

  /// Image width, pixels.
  int width() const;
  /// Image height, pixels.
  int height() const;
  /// MSAA samples actually in use (1 when multisampling is off).
  int samples() const;
  /// The options the renderer was made with.
  const RenderOptions& options() const;
  /// The camera a frame with these layers is drawn with.
  Camera camera(const FrameLayers& layers) const;
  /// Backend, OpenGL version and renderer strings, e.g. for logs and benchmarks.
  std::string info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace freeway::render
