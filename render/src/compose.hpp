#pragma once
// Turns FrameLayers into Canvas geometry: the layer order, widths and colours.

#include "canvas.hpp"
#include "freeway/render/frame.hpp"
#include "freeway/render/renderer.hpp"

namespace freeway::render::detail {

/// Clears `c` and fills it with every layer of `f`, bottom to top. The frame starts
/// as the palette's background (free space); the letterbox is drawn around the view.
/// `outlines`: the outlines of the union of f.scenario's obstacles (obstacle_outlines).
/// `static_cam`, when given, places the static layers (up to Canvas::end_static): the
/// same scale as `cam` on a larger image the renderer scrolls (the follow view).
void compose(const FrameLayers& f, const RenderOptions& o, const Camera& cam,
             const std::vector<std::vector<Vec2>>& outlines, Canvas& c, const Camera* static_cam = nullptr);

/// The witness colour for a clearance: low at 0, mid at reference/2, high from reference.
Rgba clearance_color(const Palette& p, double clearance, double reference);

}  // namespace freeway::render::detail
