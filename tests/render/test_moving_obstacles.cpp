// Moving obstacles in frames: drawn at their pose at the frame's time over the static
// layers (never from the static-layer cache), with a faint trace of where they go next.

#include <gtest/gtest.h>

#include <cmath>

#include "freeway/render/renderer.hpp"
#include "support_scenes.hpp"

using namespace freeway;
using namespace freeway::render;
using namespace freeway::render::scenes;

namespace {

Rgb at_world(const Image& img, const Camera& cam, Vec2 w) {
  const Vec2 p = cam.to_pixel(w);
  return img.at(int(std::floor(p.x)), int(std::floor(p.y)));
}

/// The test scene and a door [13, 14] x [8, 9.5] that slides 4 m to the right between
/// t = 0 and t = 2 s and stays there.
Scenario moving_scene() {
  Scenario s = test_scenario();
  Obstacle door{"door", rect(13, 8, 14, 9.5), {rect(13, 8, 14, 9.5)}};
  ObstacleMotion m;
  m.keyframes = {{0, 0, 0, 0}, {2, 4, 0, 0}};
  m.pivot = centroid(door.polygon);
  door.motion = m;
  s.obstacles.push_back(door);
  return s;
}

RenderOptions options() {
  RenderOptions o;
  o.names = NameMode::none;
  o.legend = false;
  return o;
}

}  // namespace

TEST(MovingObstacles, AreDrawnAtTheirPoseAtTheFramesTime) {
  const Scenario s = moving_scene();
  Renderer r(options());
  const Palette& pal = r.options().palette;
  FrameLayers f;
  f.scenario = &s;
  const Camera cam = r.camera(f);
  f.time = 0.0;
  const Image at0 = r.render(f);
  f.time = 1.0;
  const Image at1 = r.render(f);
  f.time = 2.0;
  const Image at2 = r.render(f);
  f.time = 7.0;
  const Image at7 = r.render(f);
  EXPECT_EQ(at_world(at0, cam, {13.5, 8.3}), rgb(pal.moving));
  EXPECT_EQ(at_world(at1, cam, {15.5, 8.3}), rgb(pal.moving));
  EXPECT_EQ(at_world(at1, cam, {13.5, 8.3}), rgb(pal.background));
  EXPECT_EQ(at_world(at2, cam, {17.5, 8.3}), rgb(pal.moving));
  EXPECT_EQ(at_world(at2, cam, {13.5, 8.3}), rgb(pal.background));
  EXPECT_TRUE(at2.pixels == at7.pixels);  // it holds its last pose, and has no trace left
  // The static obstacles are where they always are, in their own colour.
  EXPECT_EQ(at_world(at1, cam, {2, 2}), rgb(pal.obstacle));
}

TEST(MovingObstacles, LeaveAFaintTraceOfWhereTheyGoNext) {
  const Scenario s = moving_scene();
  Renderer r(options());
  const Palette& pal = r.options().palette;
  FrameLayers f;
  f.scenario = &s;
  const Camera cam = r.camera(f);
  const Image img = r.render(f);
  // The pivot's path, at 2 m/s, runs from the door's centre (13.5, 8.75) to 17.5.
  const Rgb on_path = at_world(img, cam, {16.5, 8.75});
  EXPECT_GT(diff(on_path, rgb(pal.background)), 10) << on_path;
  EXPECT_LE(diff(on_path, over(pal.moving_trace, rgb(pal.background))), 40) << on_path;
  // Nothing ahead of where it stops.
  EXPECT_EQ(at_world(img, cam, {18.25, 8.3}), rgb(pal.background));
  // Without a trace the same pixel is free space.
  RenderOptions no_trace = options();
  no_trace.trace_seconds = 0.0;
  Renderer plain(no_trace);
  EXPECT_EQ(at_world(plain.render(f), cam, {16.5, 8.75}), rgb(pal.background));
}

TEST(MovingObstacles, TheStaticLayerCacheNeverHoldsThem) {
  const Scenario s = moving_scene();
  RenderOptions cached = options(), uncached = options();
  cached.width = uncached.width = 640;
  cached.height = uncached.height = 360;
  uncached.cache_static = false;
  Renderer a(cached), b(uncached);
  FrameLayers f;
  f.scenario = &s;
  f.path = {{1, 9, 0}, {19, 9, 0}};
  Image previous;
  for (int k = 0; k < 8; ++k) {
    f.time = 0.35 * k;
    f.robot_pose = Pose{1.0 + k, 9.0, 0.0};
    const Image x = a.render(f), y = b.render(f);
    EXPECT_TRUE(x.pixels == y.pixels) << "frame " << k;
    if (k > 0 && k < 6) {
      EXPECT_FALSE(x.pixels == previous.pixels) << "frame " << k;
    }
    previous = x;
  }
}

TEST(MovingObstacles, AWorldWithoutThemDoesNotDependOnTheTime) {
  const Scenario s = test_scenario();
  Renderer r(options());
  FrameLayers f;
  f.scenario = &s;
  f.path = {{1, 9, 0}, {19, 9, 0}};
  const Image at0 = r.render(f);
  f.time = 5.0;
  EXPECT_TRUE(r.render(f).pixels == at0.pixels);
}
