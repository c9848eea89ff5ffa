#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "freeway/core/distance.hpp"
#include "freeway/render/renderer.hpp"
#include "support_scenes.hpp"

using namespace freeway;
using namespace freeway::render;
using namespace freeway::render::scenes;

namespace {

/// The colour of the image pixel under a world point.
Rgb at_world(const Image& img, const Camera& cam, Vec2 w) {
  const Vec2 p = cam.to_pixel(w);
  return img.at(int(std::floor(p.x)), int(std::floor(p.y)));
}

RenderOptions small_options() {
  RenderOptions o;
  o.width = 640;
  o.height = 360;
  return o;
}

/// C-obstacle rings alone in a 10 x 10 m view, drawn at small_options() without legend.
struct RingsImage {
  Palette pal;
  Image img;
  Camera cam;
  Rgb filled;  ///< a C-obstacle over the background
};

RingsImage render_rings(std::vector<std::vector<Vec2>> rings) {
  RenderOptions o = small_options();
  o.legend = false;
  Renderer r(o);
  FrameLayers f;
  f.view = Box{{0, 0}, {10, 10}};
  f.cso_rings = std::move(rings);
  return {o.palette, r.render(f), r.camera(f), over(o.palette.cso, rgb(o.palette.background))};
}

}  // namespace

TEST(Camera, FitsTheBoundsKeepingTheAspectRatio) {
  const Camera cam = fit_camera({{0, 0}, {20, 10}}, 640, 360, 16);
  // min((640-32)/20, (360-32)/10) = 30.4 pixels per metre, centred.
  EXPECT_DOUBLE_EQ(cam.scale, 30.4);
  const Vec2 c = cam.to_pixel({10, 5});
  EXPECT_DOUBLE_EQ(c.x, 320);
  EXPECT_DOUBLE_EQ(c.y, 180);
  const Vec2 lo = cam.to_pixel({0, 0});
  EXPECT_DOUBLE_EQ(lo.x, 16);
  EXPECT_DOUBLE_EQ(lo.y, 180 + 152);  // y grows downwards
  const Vec2 back = cam.to_world(cam.to_pixel({3.25, 7.5}));
  EXPECT_NEAR(back.x, 3.25, 1e-12);
  EXPECT_NEAR(back.y, 7.5, 1e-12);
}

TEST(Camera, DegenerateViewBecomesASquare) {
  const Camera cam = fit_camera({{2, 3}, {2, 3}}, 100, 100, 0);
  EXPECT_DOUBLE_EQ(cam.scale, 100);
  EXPECT_DOUBLE_EQ(cam.to_pixel({2, 3}).x, 50);
}

TEST(Renderer, ImageHasTheConfiguredSize) {
  Renderer r(320, 200);
  EXPECT_EQ(r.width(), 320);
  EXPECT_EQ(r.height(), 200);
  const Image img = r.render({});
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 200);
  EXPECT_EQ(img.pixels.size(), 320u * 200u * 3u);
  EXPECT_NE(r.info().find("OpenGL"), std::string::npos) << r.info();
}

TEST(Renderer, DefaultsAre1280x720With4xMsaa) {
  Renderer r;
  EXPECT_EQ(r.width(), 1280);
  EXPECT_EQ(r.height(), 720);
  EXPECT_EQ(r.samples(), 4) << r.info();
  const Image img = r.render({});
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 720);
}

TEST(Renderer, LayersLandOnTheirWorldPoints) {
  const Scenario s = test_scenario();
  const RenderOptions o = small_options();
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  f.path = {{1, 9, 0}, {19, 9, 0}};
  const Image img = r.render(f);
  const Camera cam = r.camera(f);

  EXPECT_EQ(at_world(img, cam, {2.0, 1.6}), rgb(pal.obstacle));   // inside the box
  EXPECT_EQ(at_world(img, cam, {7.0, 5.0}), rgb(pal.obstacle));   // U, left arm
  EXPECT_EQ(at_world(img, cam, {9.0, 2.0}), rgb(pal.obstacle));   // U, bottom
  EXPECT_EQ(at_world(img, cam, {14.0, 5.0}), rgb(pal.obstacle));  // U from its outline
  EXPECT_EQ(at_world(img, cam, {18.0, 6.5}), rgb(pal.obstacle));
  EXPECT_EQ(at_world(img, cam, {10.0, 9.0}), rgb(pal.path));       // on the path: yellow
  EXPECT_EQ(at_world(img, cam, {4.5, 5.0}), rgb(pal.background));  // free space
  // Inside the notches (outside the obstacles): a fan over the outline would cover these.
  EXPECT_EQ(at_world(img, cam, {9.0, 5.0}), rgb(pal.background));
  EXPECT_EQ(at_world(img, cam, {9.8, 6.5}), rgb(pal.background));
  EXPECT_EQ(at_world(img, cam, {16.0, 5.0}), rgb(pal.background));
  EXPECT_EQ(at_world(img, cam, {16.8, 6.5}), rgb(pal.background));
  // Letterbox outside the world bounds (world spans 328 of 360 rows... and 608 of 640 columns).
  EXPECT_EQ(img.at(320, 4), rgb(pal.letterbox));
}

TEST(Renderer, PathIsYellow) {
  const Palette pal;
  EXPECT_GT(pal.path.r, 200);
  EXPECT_GT(pal.path.g, 150);
  EXPECT_LT(pal.path.b, 60);
}

TEST(Renderer, MsaaGivesIntermediateColoursOnDiagonalEdges) {
  FrameLayers f;
  f.view = Box{{0, 0}, {10, 10}};
  f.path = {{1, 1, 0}, {9, 7, 0}};  // a diagonal line
  auto intermediate_pixels = [&](int samples) {
    RenderOptions o = small_options();
    o.samples = samples;
    o.legend = false;
    o.layers = layer_obstacles | layer_path;  // no scale bar: its backdrop is translucent
    Renderer r(o);
    const Image img = r.render(f);
    const Palette& p = o.palette;
    int count = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        const Rgb c = img.at(x, y);
        if (c != rgb(p.background) && c != rgb(p.path) && c != rgb(p.path_edge) && c != rgb(p.letterbox) &&
            c != rgb(p.bounds)) {
          ++count;
        }
      }
    }
    return std::pair{r.samples(), count};
  };
  const auto [s1, aliased] = intermediate_pixels(1);
  const auto [s4, smoothed] = intermediate_pixels(4);
  EXPECT_EQ(s1, 1);
  EXPECT_EQ(s4, 4);
  EXPECT_EQ(aliased, 0);
  EXPECT_GT(smoothed, 100);
}

TEST(Renderer, CObstacleRingsUseEvenOddWithHoles) {
  const auto [pal, img, cam, band] = render_rings({
      {{1, 1}, {9, 1}, {9, 9}, {1, 9}},  // outer, counter-clockwise
      {{3, 3}, {3, 7}, {7, 7}, {7, 3}},  // hole, clockwise
  });
  EXPECT_LE(diff(at_world(img, cam, {2, 5}), band), 1);
  EXPECT_LE(diff(at_world(img, cam, {8, 8}), band), 1);
  EXPECT_EQ(at_world(img, cam, {5, 5}), rgb(pal.background));      // the hole
  EXPECT_EQ(at_world(img, cam, {0.5, 0.5}), rgb(pal.background));  // outside
}

TEST(Renderer, OverlappingCObstacleRingsCancelAndLoneConvexRingsFill) {
  const auto [pal, img, cam, filled] = render_rings({
      {{1, 1}, {5, 1}, {5, 5}, {1, 5}},
      {{3, 3}, {7, 3}, {7, 7}, {3, 7}},  // overlaps the first: the overlap is even
      {{8, 8}, {9.5, 8}, {8.75, 9.5}},   // alone and convex
  });
  EXPECT_LE(diff(at_world(img, cam, {2, 2}), filled), 1);
  EXPECT_LE(diff(at_world(img, cam, {6, 6}), filled), 1);
  EXPECT_EQ(at_world(img, cam, {4, 4}), rgb(pal.background));
  EXPECT_LE(diff(at_world(img, cam, {8.75, 8.5}), filled), 1);
  EXPECT_EQ(at_world(img, cam, {8.2, 9.3}), rgb(pal.background));
}

TEST(Renderer, LayersOutsideTheViewAreHiddenByTheLetterbox) {
  const Scenario s = test_scenario();
  RenderOptions o = small_options();
  o.legend = false;
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  // The free space is a hole in a C-obstacle ring around the world bounds.
  f.cso_rings = {{{-5, -5}, {25, -5}, {25, 15}, {-5, 15}}, {{0.3, 0.3}, {19.7, 0.3}, {19.7, 9.7}, {0.3, 9.7}}};
  const Image img = r.render(f);
  const Camera cam = r.camera(f);
  EXPECT_EQ(img.at(320, 4), rgb(pal.letterbox));
  EXPECT_EQ(img.at(320, 355), rgb(pal.letterbox));
  EXPECT_LE(diff(at_world(img, cam, {10, 0.15}), over(pal.cso, rgb(pal.background))), 1);
  EXPECT_EQ(at_world(img, cam, {4.5, 5}), rgb(pal.background));
}

TEST(Renderer, NonConvexCObstacleRingLeavesItsNotchEmpty) {
  const auto [pal, img, cam, filled] = render_rings({u_shape(2, 2).vertices});
  EXPECT_LE(diff(at_world(img, cam, {3, 6}), filled), 1);
  EXPECT_LE(diff(at_world(img, cam, {5, 3}), filled), 1);
  EXPECT_EQ(at_world(img, cam, {5, 6}), rgb(pal.background));
  EXPECT_EQ(at_world(img, cam, {4.2, 7.5}), rgb(pal.background));
}

// A star whose 40 spikes reach 100 m out from a centre 40 m below the view: every ring edge
// crosses far outside the image, where the C-obstacles are clipped before the stencil
// fill. At 400 points of the view, at least 0.1 m from every edge, the pixel is filled
// exactly when the point is inside the star (the even-odd rule on the world polygon).
TEST(Renderer, CObstacleRingsFarBeyondTheImageFillTheirInside) {
  std::vector<Vec2> star;
  const Vec2 c{5, -40};
  for (int i = 0; i < 80; ++i) {
    const double t = std::numbers::pi * i / 40.0, rad = i % 2 ? 20.0 : 100.0;
    star.push_back({c.x + rad * std::sin(t), c.y + rad * std::cos(t)});
  }
  const auto [pal, img, cam, filled] = render_rings({star});
  int inside_points = 0, outside_points = 0;
  for (int iy = 0; iy < 20; ++iy) {
    for (int ix = 0; ix < 20; ++ix) {
      const Vec2 q{0.25 + 0.5 * ix, 0.25 + 0.5 * iy};
      bool in = false, near = false;
      for (std::size_t i = 0, j = star.size() - 1; i < star.size(); j = i++) {
        const Vec2 a = star[i], b = star[j];
        if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
        near = near || point_segment_distance(q, a, b).distance < 0.1;
      }
      if (near) continue;
      (in ? inside_points : outside_points)++;
      if (in) {
        EXPECT_LE(diff(at_world(img, cam, q), filled), 1) << q.x << ", " << q.y;
      } else {
        EXPECT_EQ(at_world(img, cam, q), rgb(pal.background)) << q.x << ", " << q.y;
      }
    }
  }
  EXPECT_GT(inside_points, 50);
  EXPECT_GT(outside_points, 50);
}

TEST(Renderer, CObstaclesAreTranslucentUnderOpaqueObstacles) {
  const Scenario s = test_scenario();
  RenderOptions o = small_options();
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  f.cso_rings = {{{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {0.5, 3.5}}};  // the box grown by 0.5
  const Image img = r.render(f);
  const Camera cam = r.camera(f);
  EXPECT_EQ(at_world(img, cam, {1.5, 1.5}), rgb(pal.obstacle));
  EXPECT_LE(diff(at_world(img, cam, {3.3, 1.5}), over(pal.cso, rgb(pal.background))), 1);
}

TEST(Renderer, RobotIsDrawnAtItsPose) {
  const Scenario s = test_scenario();
  RenderOptions o = small_options();
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  f.robot_pose = Pose{4.5, 6.0, std::numbers::pi / 2};  // 1 m long along y now
  const Image img = r.render(f);
  const Camera cam = r.camera(f);
  const Rgb body = over(pal.robot, rgb(pal.background));
  EXPECT_LE(diff(at_world(img, cam, {4.5, 6.4}), body), 1);
  EXPECT_LE(diff(at_world(img, cam, {4.6, 5.6}), body), 1);
  EXPECT_EQ(at_world(img, cam, {4.9, 6.0}), rgb(pal.background));  // would be inside unrotated
}

TEST(Renderer, RobotWithoutPiecesIsFilledFromItsOutline) {
  Scenario s = test_scenario();
  // An L-shaped robot, no convex pieces given.
  s.robot.polygon = poly({{0, 0}, {2, 0}, {2, 0.5}, {0.5, 0.5}, {0.5, 2}, {0, 2}});
  s.robot.pieces.clear();
  RenderOptions o = small_options();
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  f.robot_pose = Pose{4, 4, 0};
  const Image img = r.render(f);
  const Camera cam = r.camera(f);
  const Rgb body = over(pal.robot, rgb(pal.background));
  EXPECT_LE(diff(at_world(img, cam, {5.5, 4.25}), body), 1);
  EXPECT_LE(diff(at_world(img, cam, {4.25, 5.5}), body), 1);
  EXPECT_EQ(at_world(img, cam, {5.2, 5.2}), rgb(pal.background));  // the L's inner corner
}

TEST(Renderer, ContactsAreRedAndTheWitnessFollowsTheClearance) {
  const Scenario s = test_scenario();
  RenderOptions o = small_options();
  o.clearance_reference = 1.0;
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  f.contacts = {{4.5, 8.0}};
  f.clearance_witness = std::pair{Vec2{3.5, 6.0}, Vec2{5.5, 6.0}};
  f.clearance = 0.0;
  Image img = r.render(f);
  const Camera cam = r.camera(f);
  EXPECT_EQ(at_world(img, cam, {4.5, 8.0}), rgb(pal.contact));
  EXPECT_EQ(at_world(img, cam, {4.5, 6.0}), rgb(pal.clearance_low));
  f.clearance = 2.0;
  img = r.render(f);
  EXPECT_EQ(at_world(img, cam, {4.5, 6.0}), rgb(pal.clearance_high));
  f.clearance = 0.5;
  img = r.render(f);
  EXPECT_EQ(at_world(img, cam, {4.5, 6.0}), rgb(pal.clearance_mid));
}

TEST(Renderer, OverlayAndLegendDrawText) {
  const Scenario s = test_scenario();
  RenderOptions o = small_options();
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  f.path = {{1, 9, 0}, {19, 9, 0}};
  f.overlay_lines = overlay_lines({"render-test", "visibility", 1.25, 0.3, "pass"});
  ASSERT_EQ(f.overlay_lines.size(), 5u);
  EXPECT_EQ(f.overlay_lines[2], "time: 1.25 s");
  const Image img = r.render(f);
  // Text pixels (exactly the text colour) and the dark backdrop behind them.
  auto text_pixels = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += img.at(x, y) == rgb(pal.text);
    return n;
  };
  EXPECT_GT(text_pixels(0, 0, 200, 80), 100);      // overlay, top left
  EXPECT_GT(text_pixels(440, 200, 640, 360), 50);  // legend, bottom right
  EXPECT_EQ(text_pixels(200, 100, 440, 260), 0);   // nothing in the middle
  EXPECT_EQ(img.at(4, 4), over(pal.panel, rgb(pal.letterbox)));
}

TEST(Renderer, StillShowsTheWholeRunWithGhosts) {
  const Scenario s = test_scenario();
  RenderOptions o = small_options();
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers base;
  base.scenario = &s;
  base.path = {{1, 9, 0}, {19, 9, 0}};
  std::vector<Pose> trajectory;
  for (int i = 0; i <= 180; ++i) trajectory.push_back({1 + 0.1 * i, 9, 0});
  const FrameLayers still = still_frame(base, trajectory, 4);
  ASSERT_EQ(still.ghost_poses.size(), 4u);
  EXPECT_NEAR(still.ghost_poses[0].x, 1.0, 1e-9);
  EXPECT_NEAR(still.ghost_poses[1].x, 5.5, 1e-9);
  EXPECT_NEAR(still.ghost_poses[3].x, 14.5, 1e-9);
  ASSERT_TRUE(still.robot_pose);
  EXPECT_NEAR(still.robot_pose->x, 19.0, 1e-9);
  EXPECT_EQ(still.trail.size(), trajectory.size());

  const Image img = r.render(still);
  const Camera cam = r.camera(still);
  // The trail runs along the path; a ghost is faint over the path's rim just beside it.
  EXPECT_EQ(at_world(img, cam, {8.0, 9.0}), rgb(pal.trail));
  EXPECT_LE(diff(at_world(img, cam, {5.5, 9.2}), over(pal.ghost, rgb(pal.background))), 1);
  EXPECT_LE(diff(at_world(img, cam, {18.7, 9.2}), over(pal.robot, rgb(pal.background))), 1);
}

class CacheTest : public ::testing::TestWithParam<int> {
 protected:
  /// small_options() at the parameter's samples per pixel.
  RenderOptions options() const {
    RenderOptions o = small_options();
    o.samples = GetParam();
    return o;
  }
  static RenderOptions without_cache(RenderOptions o) {
    o.cache_static = false;
    return o;
  }
  /// A follow-view frame of `s` with C-obstacles, a roadmap and a path (no robot yet).
  static FrameLayers follow_frame(const Scenario& s) {
    FrameLayers f;
    f.scenario = &s;
    f.follow = true;
    f.cso_rings = {{{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {0.5, 3.5}}, u_shape(5.5, 0.5).vertices};
    f.roadmap = {{{0.2, 5}, {19.8, 5}}, {{4.5, 0.2}, {4.5, 9.8}}};
    f.path = {{1, 9, 0}, {10, 6, 0}, {19, 9, 0}};
    return f;
  }
  /// Frame k of the cached renderer against the one that redraws everything.
  static void expect_same(const Image& cached, const Image& redrawn, int k) {
    ASSERT_EQ(cached.pixels.size(), redrawn.pixels.size());
    EXPECT_TRUE(cached.pixels == redrawn.pixels) << "frame " << k;
  }
};

TEST_P(CacheTest, CachedStaticLayersGiveTheSameImage) {
  const Scenario s = test_scenario();
  const RenderOptions o = options();
  Renderer a(o), b(without_cache(o));
  FrameLayers f;
  f.scenario = &s;
  f.cso_rings = {{{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {0.5, 3.5}}, u_shape(5.5, 0.5).vertices};
  f.roadmap = {{{0.2, 5}, {19.8, 5}}, {{4.5, 0.2}, {4.5, 9.8}}};
  f.path = {{1, 9, 0}, {19, 9, 0}};
  // A run with moving, appearing and vanishing dynamic layers and one change of the
  // static layers (the path) half way.
  for (int k = 0; k < 10; ++k) {
    f.path = k < 5 ? std::vector<Pose>{{1, 9, 0}, {19, 9, 0}} : std::vector<Pose>{{1, 8, 0}, {19, 8.5, 0}};
    if (k == 3 || k == 7) {
      f.robot_pose.reset();
      f.trail.clear();
      f.contacts.clear();
      f.clearance_witness.reset();
      f.overlay_lines.clear();
    } else {
      f.robot_pose = Pose{1.0 + 2.0 * k, 9.0 - 0.5 * k, 0.3 * k};
      f.trail = {{1, 9, 0}, {2, 8, 0}, *f.robot_pose};
      f.overlay_lines = {"frame " + std::to_string(k)};
      if (k % 2)
        f.contacts = {{1.5 + 2.0 * k, 9.0 - 0.5 * k}};
      else
        f.contacts.clear();
      f.clearance_witness = std::pair{f.robot_pose->position(), Vec2{3, 3}};
    }
    ASSERT_NO_FATAL_FAILURE(expect_same(a.render(f), b.render(f), k));
  }
}

// The legend is kept with the static layers and drawn over the dynamic ones: the robot
// drives under it and away again, and the legend changes (a contact entry comes and goes)
// while the other static layers stay.
TEST_P(CacheTest, TheLegendOverTheDynamicLayersIsTheSameWithTheCache) {
  const Scenario s = test_scenario();
  const RenderOptions o = options();
  Renderer a(o), b(without_cache(o));
  FrameLayers f;
  f.scenario = &s;
  f.path = {{1, 9, 0}, {19, 1, 0}};
  Image x;
  for (int k = 0; k < 14; ++k) {
    const double t = k < 7 ? k : 13 - k;  // to the bottom right corner and back
    f.robot_pose = Pose{13.0 + t, 4.0 - 0.45 * t, 0.1 * t};
    f.trail = {{1, 9, 0}, *f.robot_pose};
    f.contacts.clear();
    if (k == 4 || k == 5 || k == 10) f.contacts = {{13.5 + t, 4.0 - 0.45 * t}};
    a.render_into(f, x);
    ASSERT_NO_FATAL_FAILURE(expect_same(x, b.render(f), k));
  }
}

// The follow view: the static layers move with the camera while the robot moves, and
// are kept while it waits (frames 3 to 6); the inset map (its backdrop kept, and drawn
// anew when the path changes at frame 8) and the read-back of only the changed tiles
// (into an image reused from frame to frame) give the same pixels too.
TEST_P(CacheTest, FollowViewFramesAreTheSameWithTheCache) {
  const Scenario s = test_scenario();
  RenderOptions o = options();
  o.legend = true;
  Renderer a(o), b(without_cache(o));
  FrameLayers f = follow_frame(s);
  Image x;
  for (int k = 0; k < 10; ++k) {
    const double t = k < 3 ? k : k < 7 ? 3 : k - 3;
    if (k == 8) f.path = {{1, 9, 0}, {10, 3, 0}, {19, 9, 0}};
    f.robot_pose = Pose{2.0 + 1.3 * t, 8.5 - 0.4 * t, 0.2 * t};
    f.trail = {{1, 9, 0}, {1.5, 8.8, 0}, *f.robot_pose};
    f.overlay_lines = {"frame " + std::to_string(k)};
    f.clearance_witness = std::pair{f.robot_pose->position(), Vec2{3, 3}};
    a.render_into(f, x);
    ASSERT_NO_FATAL_FAILURE(expect_same(x, b.render(f), k));
  }
  // Back to the whole view with the same renderer.
  f.follow = false;
  a.render_into(f, x);
  EXPECT_TRUE(x.pixels == b.render(f).pixels);
}

// The follow view's static layers come from an image larger than the frame, kept while
// the camera stays within it and redrawn when it leaves: zoomed in, the robot goes to the
// top right corner and back (and waits), so the camera crosses the image's bounds several
// times each way. Every frame is the same as from the renderer that redraws everything
// and, now and then, from a new renderer.
TEST_P(CacheTest, FollowViewScrollsAcrossTheStaticImageWithTheSamePixels) {
  const Scenario s = test_scenario();
  RenderOptions o = options();
  o.follow_px = 120.0;  // 60 px for the 1.1 m robot at 360 lines: 54 px per metre
  Renderer a(o), b(without_cache(o));
  FrameLayers f = follow_frame(s);
  Image x;
  for (int k = 0; k < 30; ++k) {
    const double t = k < 14 ? k : k < 17 ? 14 : 30 - k;  // out, wait, back
    f.robot_pose = Pose{2.0 + 1.15 * t, 1.0 + 0.6 * t, 0.15 * t};
    f.trail = {{1, 9, 0}, *f.robot_pose};
    f.overlay_lines = {"frame " + std::to_string(k)};
    a.render_into(f, x);
    ASSERT_NO_FATAL_FAILURE(expect_same(x, b.render(f), k));
    if (k % 7 == 3) {
      ASSERT_NO_FATAL_FAILURE(expect_same(x, Renderer(o).render(f), k));
    }
  }
}

// A frame so wide that the larger scroll image would pass llvmpipe's 16 384-pixel limit:
// the follow view then draws its static layers in every frame, with the same pixels.
TEST_P(CacheTest, FollowViewTooWideToScrollDrawsEveryFrameTheSame) {
  const Scenario s = test_scenario();
  RenderOptions o = options();
  o.width = 16300;
  o.height = 48;
  Renderer a(o), b(without_cache(o));
  FrameLayers f = follow_frame(s);
  Image x;
  for (int k = 0; k < 4; ++k) {
    f.robot_pose = Pose{3.0 + 0.7 * k, 5.0 - 0.2 * k, 0.1 * k};
    f.trail = {{1, 9, 0}, *f.robot_pose};
    a.render_into(f, x);
    ASSERT_NO_FATAL_FAILURE(expect_same(x, b.render(f), k));
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, CacheTest, ::testing::Values(1, 4));

TEST(Renderer, ChangedStaticLayersAreRedrawn) {
  const Scenario s = test_scenario();
  const RenderOptions o = small_options();
  const Palette& pal = o.palette;
  Renderer r(o);
  FrameLayers f;
  f.scenario = &s;
  f.path = {{1, 9, 0}, {19, 9, 0}};
  Image img = r.render(f);
  const Camera cam = r.camera(f);
  EXPECT_EQ(at_world(img, cam, {10.0, 9.0}), rgb(pal.path));
  f.path = {{1, 8.2, 0}, {19, 8.2, 0}};
  img = r.render(f);
  EXPECT_EQ(at_world(img, cam, {10.0, 9.0}), rgb(pal.background));
  EXPECT_EQ(at_world(img, cam, {10.0, 8.2}), rgb(pal.path));
}

TEST(Renderer, TwoRenderersCanAlternate) {
  Renderer a(200, 100), b(120, 120);
  FrameLayers f;
  f.view = Box{{0, 0}, {1, 1}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.render(f).width, 200);
    EXPECT_EQ(b.render(f).width, 120);
  }
}

TEST(Renderer, InvalidSizeIsAnError) {
  EXPECT_THROW(Renderer(0, 10), RenderError);
}
