#pragma once
/// Off-screen, anti-aliased rendering of frames into RGB images.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "freeway/render/frame.hpp"
#include "freeway/render/image.hpp"
#include "freeway/render/palette.hpp"

namespace freeway::render {

/// The renderer could not be set up (no OpenGL context, missing OpenGL features).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which obstacles are labelled with their names (where the name fits inside).
enum class NameMode {
  automatic,  ///< the names the scenario gave (never generated ones such as "map-12")
  all,        ///< every obstacle's, generated names too
  none,       ///< no names
};

/// The layers a frame may show, as bits of RenderOptions::layers.
enum Layer : unsigned {
  layer_obstacles = 1u << 0,     ///< world bounds, obstacles (the outlines of their union)
  layer_cso = 1u << 1,           ///< C-obstacles
  layer_roadmap = 1u << 2,       ///< roadmap / EP graph edges
  layer_alternatives = 1u << 3,  ///< further routes
  layer_path = 1u << 4,          ///< the chosen path
  layer_endpoints = 1u << 5,     ///< start and goal footprints
  layer_trail = 1u << 6,         ///< where the robot has been
  layer_robot = 1u << 7,         ///< the robot (and its ghosts)
  layer_clearance = 1u << 8,     ///< clearance witness and contacts
  layer_overlay = 1u << 9,       ///< the text panel
  layer_scale = 1u << 10,        ///< the scale bar
  layer_legend = 1u << 11,       ///< the legend
  layer_inset = 1u << 12,        ///< the inset map of a follow view
  /// Not a layer: every layer, with the roadmap faded or left out where it is dense.
  layer_auto = 1u << 31,
};

/// The layer names of RenderOptions::layers in the order of the bits: "obstacles", "cso",
/// ..., "inset"; "auto" is layer_auto.
const std::vector<std::string>& layer_names();
/// The layers of a comma-separated list of layer_names() ("auto,roadmap"); none when an
/// item is unknown or the list is empty.
std::optional<unsigned> parse_layers(std::string_view list);

/// How frames look. Widths are pixels at 720 lines and scale with min(width, height).
struct RenderOptions {
  int width = 1280;                      ///< image width, pixels (>= 16)
  int height = 720;                      ///< image height, pixels (>= 16)
  int samples = 4;                       ///< MSAA samples (1: no anti-aliasing); clamped to what the GL offers
  Palette palette;                       ///< all colours
  NameMode names = NameMode::automatic;  ///< which obstacles are labelled
  bool legend = true;                    ///< draw the legend (bottom right)
  /// The layers drawn (Layer bits); layer_auto: all, the roadmap thinned by density.
  unsigned layers = layer_auto;
  /// Follow view (FrameLayers::follow): the robot's size across, pixels at 720 lines.
  double follow_px = 40.0;
  double margin_px = 16.0;           ///< free border around the world bounds, pixels
  double clearance_reference = 0.5;  ///< clearance (m) at which the witness turns green
  double trace_seconds = 3.0;        ///< s ahead that a moving obstacle's trace shows
  /// Keep the pixels of the layers that rarely change (world, C-obstacles, obstacles,
  /// roadmap, alternatives, path, names, the whole view's scale bar, the legend) and redraw
  /// only the rest while their geometry stays identical to the previous frame's; in the
  /// follow view, keep those layers on an image larger than the frame that the camera
  /// scrolls over by whole pixels, and the inset map's backdrop (its obstacles and path) on
  /// a frame of its own. The image is the same either way.
  bool cache_static = true;
  /// OpenGL backend: "osmesa", "egl", or "" for the environment variable FREEWAY_GL when
  /// set, else OSMesa where it is built and works, else EGL.
  std::string gl;
};

/// The OpenGL backends this build has, in the order the default tries them
/// ("osmesa", "egl").
std::vector<std::string> gl_backends();

/// Draws FrameLayers with OpenGL into an off-screen multisampled framebuffer and reads
/// the result back. Owns its OpenGL context (software rendering through OSMesa or EGL); use one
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
