#pragma once
/// What one frame shows, and how world coordinates map to pixels.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::render {

/// Every layer of one frame as plain values in world coordinates (metres, radians).
/// Empty layers are not drawn. The renderer only reads these fields; the caller keeps
/// `scenario` alive during Renderer::render().
struct FrameLayers {
  /// World bounds, obstacles (filled with their convex pieces, or with the stencil
  /// even-odd rule from the outline when `pieces` is empty), the robot's shape and the
  /// start/goal footprints. May be null: then only the other layers are drawn.
  const Scenario* scenario = nullptr;
  /// The area to show; default: the scenario's bounds (or the layers' extent).
  std::optional<Box> view;
  /// Follow view: the camera centred on `robot_pose`, zoomed so the robot is
  /// RenderOptions::follow_px across (never zoomed out past the
  /// whole view), with the whole view as an inset map in the top right corner.
  bool follow = false;
  /// C-obstacle rings, filled translucent with the even-odd rule over all rings
  /// together: give outer boundaries and their holes as they come from a polygon union
  /// (any orientation, non-convex allowed); a region covered by two rings counts as a hole.
  std::vector<std::vector<Vec2>> cso_rings;
  /// Roadmap edges (thin lines).
  std::vector<std::pair<Vec2, Vec2>> roadmap;
  /// Further routes (thin lines), best first.
  std::vector<std::vector<Pose>> alternatives;
  /// The chosen path's waypoints (yellow).
  std::vector<Pose> path;
  /// The robot's past positions (a line under the robot).
  std::vector<Pose> trail;
  /// Extra faint copies of the robot (still images: poses along the route).
  std::vector<Pose> ghost_poses;
  /// The robot's current pose; none: no robot drawn.
  std::optional<Pose> robot_pose;
  /// Closest robot point and closest obstacle point (segment from the first to the second).
  std::optional<std::pair<Vec2, Vec2>> clearance_witness;
  /// Clearance in metres that colours the witness (red near 0, green at or above
  /// RenderOptions::clearance_reference); default: the witness segment's length.
  std::optional<double> clearance;
  /// Contact points (red dots).
  std::vector<Vec2> contacts;
  /// Text lines shown top left (scenario, planner, time, clearance, verdict ...).
  std::vector<std::string> overlay_lines;
  /// s: the scenario's moving obstacles are drawn at their pose at this time, over the
  /// static layers (never cached with them), each with a faint trace of where it goes
  /// over the next RenderOptions::trace_seconds: its outline at later times and the
  /// path of its pivot. Obstacles that do not move do not depend on it.
  double time = 0.0;
};

/// Facts for the standard text overlay; empty/absent fields are left out.
struct OverlayInfo {
  std::string scenario;                        ///< scenario name
  std::string planner;                         ///< method (and search) name
  std::optional<double> time;                  ///< simulated time, seconds
  std::optional<double> clearance;             ///< current or minimum clearance, metres
  std::string verdict;                         ///< e.g. "pass", "fail: collision", "running"
  std::optional<double> speed = std::nullopt;  ///< video speed-up, shown after the time when not 1
};

/// The overlay lines for `info`, e.g. "scenario: maze", "time: 3.20 s".
std::vector<std::string> overlay_lines(const OverlayInfo& info);

/// A uniform scale plus offset from world coordinates (y up) to pixel coordinates
/// (origin at the image's top-left corner, y down; pixel (i, j) covers
/// [i, i+1) x [j, j+1), so its centre is at (i + 0.5, j + 0.5)).
struct Camera {
  int width = 0;       ///< image width, pixels
  int height = 0;      ///< image height, pixels
  double scale = 1.0;  ///< pixels per metre
  Vec2 world_origin;   ///< world point that maps to `pixel_origin`
  Vec2 pixel_origin;   ///< pixel position of `world_origin`

  /// Pixel position of a world point.
  Vec2 to_pixel(Vec2 world) const {
    return {pixel_origin.x + (world.x - world_origin.x) * scale, pixel_origin.y - (world.y - world_origin.y) * scale};
  }
  /// World point at a pixel position.
  Vec2 to_world(Vec2 pixel) const {
    return {world_origin.x + (pixel.x - pixel_origin.x) / scale, world_origin.y - (pixel.y - pixel_origin.y) / scale};
  }
};

/// The camera that shows all of `view`, as large as fits in width x height minus
/// `margin_px` on every side, centred, keeping the aspect ratio (letterbox). A view of
/// zero width or height is widened to a square around its centre.
Camera fit_camera(const Box& view, int width, int height, double margin_px);

/// The follow-view camera: centred on `centre`, `robot_px` pixels per `robot_size` metres
/// (a point robot: 1/8 of the whole view across), but never zoomed out past `whole`.
/// `centre` is within half a pixel of the image's centre: the camera's pixel origin is a
/// whole pixel, so the world moves on screen by whole pixels from frame to frame.
Camera follow_camera(const Camera& whole, Vec2 centre, double robot_size, double robot_px);

/// A scale bar length for `scale` pixels per metre: the 1, 2 or 5 x 10^k metres closest
/// to `target_px` pixels without exceeding it (at least the smallest such length).
double scale_bar_length(double scale, double target_px);

/// The area a frame shows: `layers.view`, else the scenario's bounds, else the extent
/// of all layers (a unit box around the origin when there is nothing).
Box frame_view(const FrameLayers& layers);

/// A still image of a whole run: `layers` with `trajectory` as the trail, the robot
/// drawn faint at `ghosts` poses evenly spaced (by distance travelled) along the
/// trajectory — or along `layers.path` when the trajectory has fewer than two poses —
/// and at the final pose (the last trajectory pose, else the path's last waypoint,
/// else the scenario's goal).
FrameLayers still_frame(FrameLayers layers, const std::vector<Pose>& trajectory, std::size_t ghosts = 8);

}  // namespace freeway::render
