// Pictures that read at any scale (issue 21): union outlines, names, roadmap density,
// the heading marker, the follow view with its inset, the scale bar, layers, and the two
// OpenGL backends giving the same pixels.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "freeway/core/options.hpp"
#include "freeway/render/renderer.hpp"
#include "support_scenes.hpp"

using namespace freeway;
using namespace freeway::render;
using namespace freeway::render::scenes;

namespace {

RenderOptions small_options() {
  RenderOptions o;
  o.width = 640;
  o.height = 360;
  o.legend = false;
  return o;
}

Rgb at_world(const Image& img, const Camera& cam, Vec2 w) {
  const Vec2 p = cam.to_pixel(w);
  return img.at(int(std::floor(p.x)), int(std::floor(p.y)));
}

/// Pixels of colour `c` (within `tol` per channel) in [x0, x1) x [y0, y1).
int count(const Image& img, Rgb c, int tol, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = img.width;
  if (y1 < 0) y1 = img.height;
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) n += diff(img.at(x, y), c) <= tol;
  return n;
}

/// FREEWAY_GL set to `value` (unset when empty) for the scope.
struct ScopedGl {
  std::string saved;
  bool had = false;
  explicit ScopedGl(const std::string& value) {
    if (const char* v = std::getenv("FREEWAY_GL")) {
      saved = v;
      had = true;
    }
    value.empty() ? ::unsetenv("FREEWAY_GL") : ::setenv("FREEWAY_GL", value.c_str(), 1);
  }
  ~ScopedGl() { had ? ::setenv("FREEWAY_GL", saved.c_str(), 1) : ::unsetenv("FREEWAY_GL"); }
};

/// Every layer of the test scenario at once, the robot mid-way.
FrameLayers busy_frame(const Scenario& s) {
  FrameLayers f;
  f.scenario = &s;
  f.cso_rings = {{{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {0.5, 3.5}}};
  for (int i = 0; i < 8; ++i) f.roadmap.push_back({{1.0 + i, 8.0}, {2.0 + i, 5.0}});
  f.path = {s.start, {10, 8, 0}, s.goal};
  f.alternatives = {{s.start, {10, 9.5, 0}, s.goal}};
  f.trail = {s.start, {5, 8.5, 0}};
  f.robot_pose = Pose{5, 8.5, 0.4};
  f.clearance_witness = std::pair{Vec2{5, 8.5}, Vec2{5, 7}};
  f.contacts = {{6, 8}};
  f.overlay_lines = overlay_lines({"render-test", "cso", 1.5, 0.25, "running", 2.0});
  return f;
}

}  // namespace

// --- OpenGL backends --------------------------------------------------------------

TEST(GlBackends, BothBackendsAreBuilt) {
  // CI installs libosmesa6-dev and libegl-dev: both must be there.
  const std::vector<std::string> built = gl_backends();
  EXPECT_NE(std::find(built.begin(), built.end(), "egl"), built.end()) << "EGL backend not built (libegl-dev)";
  EXPECT_NE(std::find(built.begin(), built.end(), "osmesa"), built.end())
      << "OSMesa backend not built (libosmesa6-dev)";
}

TEST(GlBackends, FreewayGlChoosesTheBackend) {
  for (const std::string& gl : gl_backends()) {
    ScopedGl env(gl);
    Renderer r(small_options());
    const std::string prefix = gl == "egl" ? "EGL " : "OSMesa ";
    EXPECT_EQ(r.info().rfind(prefix, 0), 0u) << r.info();
    EXPECT_NE(r.info().find("llvmpipe"), std::string::npos) << r.info();
  }
  ScopedGl env("vulkan");
  try {
    Renderer r(small_options());
    FAIL() << "an unknown backend was accepted";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("FREEWAY_GL: unknown OpenGL backend \"vulkan\"; expected egl or osmesa"),
              std::string::npos)
        << e.what();
  }
}

// The backends share the rasteriser (llvmpipe): the same frames, pixel for pixel, with
// and without MSAA and through the static-layer cache.
TEST(GlBackends, EglAndOsMesaGiveIdenticalImages) {
  const Scenario s = test_scenario();
  for (int samples : {1, 4}) {
    std::vector<Image> images[2];
    int k = 0;
    for (const char* gl : {"osmesa", "egl"}) {
      RenderOptions o = small_options();
      o.gl = gl;
      o.samples = samples;
      o.legend = true;
      Renderer r(o);
      FrameLayers f = busy_frame(s);
      images[k].push_back(r.render(f));
      f.robot_pose = Pose{9, 8.2, -0.3};
      images[k].push_back(r.render(f));  // the static layers from the cache
      f.follow = true;
      images[k].push_back(r.render(f));
      ++k;
    }
    for (std::size_t i = 0; i < images[0].size(); ++i) {
      EXPECT_TRUE(images[0][i].pixels == images[1][i].pixels) << "frame " << i << ", " << samples << " samples";
    }
  }
}

// --- obstacles and names ----------------------------------------------------------

TEST(Legibility, TouchingObstaclesAreOutlinedAsOne) {
  Scenario s;
  s.bounds = {{0, 0}, {10, 10}};
  s.obstacles.push_back({"a", rect(2, 2, 5, 6), {rect(2, 2, 5, 6)}});
  s.obstacles.push_back({"b", rect(5, 2, 8, 6), {rect(5, 2, 8, 6)}});
  FrameLayers f;
  f.scenario = &s;
  RenderOptions o = small_options();
  o.width = 1280;  // outlines 1.5 px wide
  o.height = 720;
  Renderer r(o);
  const Image img = r.render(f);
  const Camera cam = r.camera(f);
  const Palette p;
  // The shared edge x = 5 is inside the union: filled, not outlined.
  EXPECT_LE(diff(at_world(img, cam, {5.0, 4.0}), rgb(p.obstacle)), 2) << at_world(img, cam, {5.0, 4.0});
  // The union's own boundary is outlined: darker than the fill.
  for (const Vec2 w : {Vec2{2.0, 4.0}, Vec2{8.0, 4.0}, Vec2{4.0, 6.0}, Vec2{6.0, 2.0}}) {
    const Rgb edge = at_world(img, cam, w);
    EXPECT_GT(diff(edge, rgb(p.obstacle)), 15) << w.x << ", " << w.y << ": " << edge;
    EXPECT_LT(diff(edge, rgb(p.obstacle_edge)), diff(rgb(p.obstacle), rgb(p.obstacle_edge))) << edge;
  }
}

TEST(Legibility, GeneratedNamesAreLeftOutUnlessAsked) {
  Scenario s;
  s.bounds = {{0, 0}, {10, 10}};
  s.obstacles.push_back({"named-wall", rect(1, 1, 9, 4), {rect(1, 1, 9, 4)}});
  s.obstacles.push_back({"map-7", rect(1, 6, 9, 9), {rect(1, 6, 9, 9)}, true});
  FrameLayers f;
  f.scenario = &s;
  const Palette p;
  auto labels = [&](NameMode mode) {
    RenderOptions o = small_options();
    o.names = mode;
    Renderer r(o);
    const Image img = r.render(f);
    const Camera cam = r.camera(f);
    const Vec2 a = cam.to_pixel({1, 4}), b = cam.to_pixel({9, 1}), c = cam.to_pixel({1, 9}), d = cam.to_pixel({9, 6});
    // Label pixels: inside the obstacle, far lighter than its fill.
    auto light = [&](Vec2 lo, Vec2 hi) {
      int n = 0;
      for (int y = int(lo.y) + 2; y < int(hi.y) - 2; ++y)
        for (int x = int(lo.x) + 2; x < int(hi.x) - 2; ++x) n += diff(img.at(x, y), rgb(p.obstacle)) > 60;
      return n;
    };
    return std::pair{light(a, b), light(c, d)};
  };
  const auto [named_auto, generated_auto] = labels(NameMode::automatic);
  EXPECT_GT(named_auto, 20);
  EXPECT_EQ(generated_auto, 0);
  const auto [named_all, generated_all] = labels(NameMode::all);
  EXPECT_GT(named_all, 20);
  EXPECT_GT(generated_all, 20);
  const auto [named_none, generated_none] = labels(NameMode::none);
  EXPECT_EQ(named_none, 0);
  EXPECT_EQ(generated_none, 0);
}

// --- roadmap density --------------------------------------------------------------

TEST(Legibility, DenseRoadmapsFadeThenDisappearUnlessAskedFor) {
  // A grid of edges every `step` metres in a 10 x 10 m world (about 32 px per metre).
  auto grid = [](double step) {
    FrameLayers f;
    f.view = Box{{0, 0}, {10, 10}};
    for (double t = 0.05; t < 10.0; t += step) {
      f.roadmap.push_back({{t, 0.0}, {t, 10.0}});
      f.roadmap.push_back({{0.0, t}, {10.0, t}});
    }
    return f;
  };
  const Palette p;
  auto roadmap_pixels = [&](const FrameLayers& f, unsigned layers) {
    RenderOptions o = small_options();
    o.layers = layers;
    Renderer r(o);
    const Image img = r.render(f);
    return std::pair{count(img, rgb(p.roadmap), 3), count(img, rgb(p.background), 0)};
  };
  const auto [sparse, sparse_bg] = roadmap_pixels(grid(1.0), layer_auto);  // ~0.06 / px: in full
  EXPECT_GT(sparse, 800);
  const auto [faded, faded_bg] = roadmap_pixels(grid(0.3), layer_auto);  // ~0.2 / px: faded
  EXPECT_EQ(faded, 0);
  EXPECT_LT(faded_bg, sparse_bg);                                             // drawn, in a paler colour
  const auto [omitted, omitted_bg] = roadmap_pixels(grid(0.05), layer_auto);  // ~1.3 / px: left out
  EXPECT_EQ(omitted, 0);
  EXPECT_GT(omitted_bg, faded_bg);
  const auto [forced, forced_bg] = roadmap_pixels(grid(0.05), layer_auto | layer_roadmap);
  EXPECT_GT(forced, 20000);
  const auto [explicit_, explicit_bg] = roadmap_pixels(grid(0.3), layer_roadmap | layer_obstacles);
  EXPECT_GT(explicit_, 3000);
}

// --- the robot at every scale -----------------------------------------------------

TEST(Legibility, ATinyRobotGetsAFixedSizeHeadingMarker) {
  Scenario s;
  s.bounds = {{0, 0}, {256, 256}};
  s.robot.polygon = rect(-0.3, -0.3, 0.3, 0.3);
  s.robot.pieces = {s.robot.polygon};
  s.start = {20, 20, 0};
  s.goal = {230, 230, 0};
  RenderOptions o = small_options();
  o.layers = layer_obstacles | layer_robot;
  Renderer r(o);
  const Palette p;
  // How far the marker reaches ahead of and behind the robot's point along x.
  auto reach = [&](double theta) {
    FrameLayers f;
    f.scenario = &s;
    f.robot_pose = Pose{128, 128, theta};
    const Image img = r.render(f);
    const Camera cam = r.camera(f);
    EXPECT_LT(0.6 * cam.scale, 1.0);  // the robot itself is under a pixel
    const Vec2 c = cam.to_pixel({128, 128});
    const int row = int(std::floor(c.y));
    double right = 0.0, left = 0.0;
    int marked = 0;
    for (int x = int(c.x) - 15; x <= int(c.x) + 15; ++x) {
      if (diff(img.at(x, row), rgb(p.background)) <= 20) continue;
      ++marked;
      right = std::max(right, x + 0.5 - c.x);
      left = std::max(left, c.x - (x + 0.5));
    }
    EXPECT_GE(marked, 6) << "no marker at theta " << theta;
    return std::pair{right, left};
  };
  // An arrow 16 px long at 720 lines (8 px here), its tip 6 px ahead, its base 2 px behind.
  const auto [ahead_r, ahead_l] = reach(0.0);
  EXPECT_GE(ahead_r, 5.0);
  EXPECT_LE(ahead_l, 4.0);
  EXPECT_GT(ahead_r, ahead_l + 1.5);
  const auto [back_r, back_l] = reach(std::numbers::pi);
  EXPECT_GT(back_l, back_r + 1.5);
}

TEST(FollowView, TheCameraCentresTheRobotAtItsSizeWithAnInset) {
  Scenario s;
  s.bounds = {{0, 0}, {256, 256}};
  s.obstacles.push_back({"wall", rect(100, 90, 110, 170), {rect(100, 90, 110, 170)}});
  s.robot.polygon = rect(-0.3, -0.3, 0.3, 0.3);
  s.robot.pieces = {s.robot.polygon};
  s.start = {20, 20, 0};
  s.goal = {230, 230, 0};
  FrameLayers f;
  f.scenario = &s;
  f.robot_pose = Pose{98, 130, 0.0};
  f.path = {s.start, {98, 130, 0}, s.goal};
  f.follow = true;
  RenderOptions o = small_options();
  Renderer r(o);
  const Image img = r.render(f);
  const Camera cam = r.camera(f);
  // 40 px at 720 lines is 20 px at 360: the robot's diameter (2 x 0.42 m) across.
  EXPECT_NEAR(cam.scale, 20.0 / (2.0 * s.robot.radius()), 1e-9);
  const Vec2 c = cam.to_pixel({98, 130});
  EXPECT_NEAR(c.x, 320.0, 0.5);  // the camera moves by whole pixels
  EXPECT_NEAR(c.y, 180.0, 0.5);
  const Palette p;
  const Rgb fill = over(p.robot, rgb(p.background));
  EXPECT_LE(diff(img.at(320 + 4, 180 + 4), fill), 12) << img.at(324, 184);
  // The wall 2 m to the right is on screen, at the camera's scale (away from its name).
  EXPECT_LE(diff(at_world(img, cam, {103, 128}), rgb(p.obstacle)), 2);
  // The inset (top right) shows the camera's rectangle in the contact colour.
  EXPECT_GT(count(img, rgb(p.contact), 80, 440, 0, 640, 140), 4);
  // Whole view: no inset, the robot becomes a marker.
  f.follow = false;
  const Image whole = r.render(f);
  EXPECT_EQ(count(whole, rgb(p.contact), 80, 440, 0, 640, 140), 0);
}

// The world moves on screen by whole pixels (the renderer scrolls its static layers),
// the followed point within half a pixel of the centre.
TEST(FollowView, MovesTheWorldByWholePixels) {
  const Camera whole = fit_camera({{0, 0}, {10, 10}}, 641, 361, 16);
  for (const Vec2 centre : {Vec2{5, 5}, Vec2{1.234, 8.765}, Vec2{9.99, 0.01}, Vec2{-3.3, 12.7}}) {
    const Camera cam = follow_camera(whole, centre, 0.7, 40.0);
    EXPECT_EQ(cam.pixel_origin.x, std::round(cam.pixel_origin.x));
    EXPECT_EQ(cam.pixel_origin.y, std::round(cam.pixel_origin.y));
    const Vec2 c = cam.to_pixel(centre);
    EXPECT_LE(std::abs(c.x - 320.5), 0.5) << c.x;
    EXPECT_LE(std::abs(c.y - 180.5), 0.5) << c.y;
  }
}

TEST(FollowView, NeverZoomsOutPastTheWholeView) {
  const Camera whole = fit_camera({{0, 0}, {10, 10}}, 640, 360, 16);
  const Camera follow = follow_camera(whole, {5, 5}, 4.0, 40.0);  // 10 px per metre < whole
  EXPECT_DOUBLE_EQ(follow.scale, whole.scale);
  EXPECT_DOUBLE_EQ(follow_camera(whole, {5, 5}, 0.5, 40.0).scale, 80.0);
  // A point robot: 1/8 of the whole view across.
  EXPECT_DOUBLE_EQ(follow_camera(whole, {5, 5}, 0.0, 328.0).scale, 328.0 / (360.0 / whole.scale / 8.0));
}

// --- overlay --------------------------------------------------------------------------

TEST(Overlay, ScaleBarLengthsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(scale_bar_length(30.4, 120.0), 2.0);   // 3.95 m fit
  EXPECT_DOUBLE_EQ(scale_bar_length(1.28, 120.0), 50.0);  // 93.8 m fit
  EXPECT_DOUBLE_EQ(scale_bar_length(100.0, 120.0), 1.0);
  EXPECT_DOUBLE_EQ(scale_bar_length(300.0, 120.0), 0.2);
  EXPECT_DOUBLE_EQ(scale_bar_length(24.0, 120.0), 5.0);
}

TEST(Overlay, TimeShowsTheSpeedUp) {
  EXPECT_EQ(overlay_lines({"", "", 3.2, std::nullopt, "", 5.0}), std::vector<std::string>{"time: 3.20 s (5x)"});
  EXPECT_EQ(overlay_lines({"", "", 3.2, std::nullopt, "", 1.0}), std::vector<std::string>{"time: 3.20 s"});
  EXPECT_EQ(overlay_lines({"", "", 3.2, std::nullopt, "", 2.5}), std::vector<std::string>{"time: 3.20 s (2.50x)"});
}

TEST(Overlay, TheScaleBarIsDrawnBottomLeft) {
  FrameLayers f;
  f.view = Box{{0, 0}, {10, 10}};
  const Palette p;
  RenderOptions o = small_options();
  Renderer r(o);
  const Image with = r.render(f);
  o.layers = layer_obstacles;
  Renderer bare(o);
  const Image without = bare.render(f);
  // Over the letterbox (the world is x 156..484): the bar and its label in the text colour.
  auto bright = [&](const Image& img) {
    int n = 0;
    for (int y = 300; y < 360; ++y)
      for (int x = 0; x < 150; ++x) n += diff(img.at(x, y), rgb(p.letterbox)) > 60;
    return n;
  };
  EXPECT_GT(bright(with), 40);
  EXPECT_EQ(bright(without), 0);
}

// --- layers -----------------------------------------------------------------------

TEST(Layers, ParseTheOptionTablesChoices) {
  const opts::OptionSpec* spec = opts::find_option(opts::Block::render, "layers");
  ASSERT_NE(spec, nullptr);
  std::vector<std::string> expected = {"auto"};
  for (const std::string& n : layer_names()) expected.push_back(n);
  EXPECT_EQ(spec->choices, expected);  // the table and the renderer name the same layers
  for (std::size_t i = 0; i < layer_names().size(); ++i) {
    EXPECT_EQ(parse_layers(layer_names()[i]), 1u << i) << layer_names()[i];
  }
  EXPECT_EQ(parse_layers("auto"), unsigned(layer_auto));
  EXPECT_EQ(parse_layers("auto,roadmap"), unsigned(layer_auto | layer_roadmap));
  EXPECT_EQ(parse_layers("path,robot"), unsigned(layer_path | layer_robot));
  EXPECT_EQ(parse_layers("path,"), std::nullopt);
  EXPECT_EQ(parse_layers("paths"), std::nullopt);
  EXPECT_EQ(parse_layers(""), std::nullopt);
  // The table checks the same lists, naming the bad item.
  ParamValue bad = std::string("path,robots");
  EXPECT_NE(opts::check_option(*spec, bad).find("invalid item \"robots\""), std::string::npos);
  EXPECT_NE(opts::check_option(*spec, bad).find("did you mean \"robot\"?"), std::string::npos);
  ParamValue good = std::string("auto,roadmap");
  EXPECT_EQ(opts::check_option(*spec, good), "");
}

TEST(Layers, OnlyTheChosenLayersAreDrawn) {
  const Scenario s = test_scenario();
  const FrameLayers f = busy_frame(s);
  const Palette p;
  RenderOptions o = small_options();
  o.layers = layer_obstacles | layer_robot;
  Renderer r(o);
  const Image img = r.render(f);
  EXPECT_EQ(count(img, rgb(p.path), 3), 0);
  EXPECT_EQ(count(img, rgb(p.contact), 3), 0);
  EXPECT_EQ(count(img, rgb(p.trail), 3), 0);
  EXPECT_GT(count(img, rgb(p.obstacle), 2), 1000);
  EXPECT_GT(count(img, over(p.robot, rgb(p.background)), 6), 50);
}
