#pragma once
/// Colours of every layer a frame can show, in one place.

#include <cstdint>

namespace freeway::render {

/// An 8-bit colour with straight (not premultiplied) alpha; 255 is opaque.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba&) const = default;
};

/// The colours of all layers. Translucent entries are blended over what is below.
struct Palette {
  Rgba letterbox{34, 36, 42};          ///< image area outside the world bounds
  Rgba background{246, 246, 241};      ///< free space inside the world bounds
  Rgba bounds{70, 70, 78};             ///< world bounds outline
  Rgba obstacle{84, 94, 116};          ///< obstacle fill
  Rgba obstacle_edge{40, 45, 60};      ///< obstacle outline
  Rgba obstacle_label{236, 238, 244};  ///< obstacle names
  Rgba moving{150, 72, 64};            ///< moving obstacle fill, at the frame's time
  Rgba moving_edge{74, 30, 26};        ///< moving obstacle outline
  Rgba moving_trace{150, 72, 64, 70};  ///< where a moving obstacle goes next (thin lines)
  /// C-obstacles, translucent over the background (blended once on the CPU: they are
  /// the first layer over the uniform background, so they are drawn opaque).
  Rgba cso{236, 132, 52, 90};
  /// Roadmap edges (one-pixel lines). Opaque by default: blending thousands of
  /// edges per sample costs more than the rest of the frame; any alpha works.
  Rgba roadmap{146, 176, 224};
  Rgba alternative{150, 90, 196, 230};  ///< alternative routes (thin)
  Rgba path{255, 204, 0};               ///< the chosen path (yellow)
  Rgba path_edge{110, 84, 0};           ///< dark rim under the path for contrast
  Rgba trail{0, 150, 136};              ///< where the robot has been
  Rgba robot{40, 110, 220, 235};        ///< robot fill
  Rgba robot_edge{14, 46, 112};         ///< robot outline
  Rgba ghost{40, 110, 220, 55};         ///< robot at earlier poses (still images)
  Rgba start{40, 160, 70};              ///< start footprint and marker
  Rgba goal{196, 56, 170};              ///< goal footprint and marker
  Rgba clearance_low{228, 30, 30};      ///< clearance witness at clearance 0
  Rgba clearance_mid{240, 170, 20};     ///< clearance witness at half the reference
  Rgba clearance_high{30, 180, 60};     ///< clearance witness at or above the reference
  Rgba contact{235, 20, 20};            ///< contact points
  Rgba text{242, 242, 242};             ///< overlay and legend text
  Rgba panel{0, 0, 0, 160};             ///< overlay and legend backdrop
};

}  // namespace freeway::render
