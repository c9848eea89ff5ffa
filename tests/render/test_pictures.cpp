// The pictures `freeway run` draws, end to end through the real program: golden images of
// the bundled scenarios and of a map-sized world, the same pixels from both OpenGL
// backends, and a follow-view video of the map run in which the robot is visible in every
// frame.
//
// Golden images live in tests/fixtures/render/. Tolerance: a pixel differs when one
// of its channels is more than 24 levels off, and at most 0.2 % of the pixels may differ
// (another Mesa may round multisampling and lines a little differently). Regenerate them
// after an intended change of the drawing with
//   FREEWAY_UPDATE_GOLDEN=1 build/tests/test_render_pictures

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "freeway/render/image.hpp"
#include "freeway/render/palette.hpp"
#include "freeway/render/renderer.hpp"
#include "freeway/render/video.hpp"
#include "support_scenes.hpp"

using namespace freeway::render;
namespace fs = std::filesystem;

namespace {

constexpr int kChannelTolerance = 24;
constexpr double kPixelFraction = 0.002;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("freeway-pictures-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

struct Result {
  int code = -1;
  std::string out;
};

/// Runs the freeway binary with `args` (stderr joined), with FREEWAY_GL=`gl` when not empty.
Result run_freeway(const std::string& args, const std::string& gl = "") {
  const std::string cmd =
      (gl.empty() ? std::string() : "FREEWAY_GL=" + gl + " ") + FREEWAY_BINARY + " " + args + " 2>&1";
  Result r;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) r.out += buf;
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return r;
}

bool updating() {
  const char* v = std::getenv("FREEWAY_UPDATE_GOLDEN");
  return v && *v && std::string(v) != "0";
}

fs::path golden(const std::string& name) {
  return fs::path(FREEWAY_FIXTURE_DIR) / "render" / (name + ".png");
}

/// Compares `actual` with the golden image `name` within the tolerance (or replaces the
/// golden image when updating).
void expect_golden(const fs::path& actual, const std::string& name) {
  ASSERT_TRUE(fs::exists(actual)) << actual;
  if (updating()) {
    fs::create_directories(golden(name).parent_path());
    fs::copy_file(actual, golden(name), fs::copy_options::overwrite_existing);
    return;
  }
  ASSERT_TRUE(fs::exists(golden(name))) << "no golden image " << golden(name) << " (FREEWAY_UPDATE_GOLDEN=1 writes it)";
  const Image a = read_png(actual.string()), g = read_png(golden(name).string());
  ASSERT_EQ(a.width, g.width) << name;
  ASSERT_EQ(a.height, g.height) << name;
  std::size_t off = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) off += scenes::diff(a.at(x, y), g.at(x, y)) > kChannelTolerance;
  const double fraction = double(off) / (double(a.width) * a.height);
  EXPECT_LE(fraction, kPixelFraction) << name << ": " << off << " pixels differ from " << golden(name) << " (kept "
                                      << actual << ")";
}

std::vector<fs::path> bundled_scenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    if (e.path().extension() == ".json" && e.path().filename() != "scenario.schema.json") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool built(const std::string& gl) {
  const std::vector<std::string> b = gl_backends();
  return std::find(b.begin(), b.end(), gl) != b.end();
}

}  // namespace

// Every bundled scenario's run still, as the README's picture is made (the geometry on, a
// 0.05 m margin), matches its golden image, and EGL draws exactly what OSMesa draws.
TEST(Pictures, BundledRunsMatchTheirGoldenImagesOnBothBackends) {
  ASSERT_TRUE(built("egl")) << "the EGL backend is not built (libegl-dev)";
  ASSERT_TRUE(built("osmesa")) << "the OSMesa backend is not built (libosmesa6-dev)";
  const fs::path dir = temp_dir("bundled");
  const std::vector<fs::path> files = bundled_scenarios();
  ASSERT_GE(files.size(), 10u);
  for (const fs::path& file : files) {
    const std::string name = file.stem().string();
    SCOPED_TRACE(name);
    const std::string plan = (dir / (name + "-plan.json")).string();
    const Result p = run_freeway("plan " + file.string() + " --margin 0.05 --geometry -o " + plan);
    ASSERT_NE(p.code, 2) << p.out;
    if (p.code != 0) continue;  // no path: nothing to run (the plan's still is another test's)
    fs::path still[2];
    int k = 0;
    for (const char* gl : {"osmesa", "egl"}) {
      still[k] = dir / (name + "-" + gl + ".png");
      const Result r = run_freeway("run " + file.string() + " --plan " + plan + " --width 480 --height 270 --still " +
                                       still[k].string() + " -o " + (dir / "run.json").string(),
                                   gl);
      ASSERT_NE(r.code, 2) << r.out;
      ASSERT_EQ(r.out.find("not written"), std::string::npos) << r.out;
      ++k;
    }
    const Image a = read_png(still[0].string()), b = read_png(still[1].string());
    EXPECT_TRUE(a.pixels == b.pixels) << "EGL and OSMesa differ";
    expect_golden(still[0], name);
  }
  fs::remove_all(dir);
}

// The map run of issue 21 (AR0011SR, 0.5 m cells, a 0.6 m robot in a 256 m world): the
// whole-view still matches its golden image, and in every frame of the follow-view video
// the robot is at the centre, its pixels far from the background's colour; the 46 s run
// is sped up to a video of at most 20 s.
TEST(Pictures, MapRunStillAndFollowVideoShowTheRobot) {
  ASSERT_TRUE(find_executable("ffmpeg")) << "ffmpeg is missing (Debian package ffmpeg)";
  const fs::path map = fs::path(FREEWAY_MOVINGAI_DIR) / "AR0011SR.map";
  ASSERT_TRUE(fs::exists(map)) << map << " is missing: set FREEWAY_MOVINGAI_DIR to the MovingAI maps";
  const fs::path dir = temp_dir("map");
  nlohmann::json s = {
      {"format", "freeway/scenario@1"},
      {"name", "AR0011SR"},
      {"bounds", {0, 0, 256, 256}},
      {"robot", {{"polygon", {{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}}}}},
      {"obstacles", nlohmann::json::array()},
      {"map", {{"movingai", map.string()}, {"cell", 0.5}}},
      {"start", {122.25, 185.25, 0}},
      {"goal", {179.75, 188.25, 0}},
  };
  const fs::path file = dir / "ar0011sr.json";
  std::ofstream(file) << s.dump(2);
  constexpr int W = 480, H = 270;
  constexpr double fps = 10;
  const fs::path still = dir / "still.png", video = dir / "follow.mp4", run = dir / "run.json";
  const Result r = run_freeway("run " + file.string() + " --margin 0.05 --width " + std::to_string(W) + " --height " +
                               std::to_string(H) + " --fps 10 --still " + still.string() + " --video " +
                               video.string() + " --view follow -o " + run.string());
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(r.out.find("not written"), std::string::npos) << r.out;
  expect_golden(still, "AR0011SR");

  const double sim_time = nlohmann::json::parse(std::ifstream(run)).at("sim").at("sim_time").get<double>();
  ASSERT_GT(sim_time, 20.0);  // long enough to be sped up
  const std::string cmd = "ffmpeg -v error -i " + video.string() + " -f rawvideo -pix_fmt rgb24 -";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  Image frame(W, H);
  const Rgb background = scenes::rgb(Palette{}.background);
  std::size_t frames = 0, invisible = 0;
  while (std::fread(frame.pixels.data(), 1, frame.pixels.size(), p) == frame.pixels.size()) {
    ++frames;
    // The robot (fill, outline and reference dot) covers the 5 x 5 pixels at the centre.
    int far = 0;
    for (int y = H / 2 - 2; y <= H / 2 + 2; ++y)
      for (int x = W / 2 - 2; x <= W / 2 + 2; ++x) far += scenes::diff(frame.at(x, y), background) > 60;
    if (far < 25) {
      ++invisible;
      ADD_FAILURE() << "frame " << frames - 1 << ": the robot is not visible at the centre";
    }
  }
  ::pclose(p);
  EXPECT_EQ(invisible, 0u);
  EXPECT_GE(frames, 100u);
  EXPECT_LE(double(frames), 20.0 * fps + 1.0) << "the video is not sped up";
  fs::remove_all(dir);
}

// A frame among moving obstacles (built in memory): a door sliding open, a bar revolving
// about its hinge and a block crossing the corridor, each at its pose at t = 5 s with the
// trace of where it goes next, over the static walls; the same pixels from both backends.
TEST(Pictures, MovingObstaclesFrameMatchesItsGoldenImage) {
  ASSERT_TRUE(built("egl")) << "the EGL backend is not built (libegl-dev)";
  ASSERT_TRUE(built("osmesa")) << "the OSMesa backend is not built (libosmesa6-dev)";
  using freeway::Keyframe;
  using freeway::Obstacle;
  using freeway::ObstacleMotion;
  using freeway::Repeat;
  using freeway::Scenario;
  auto moving = [](const std::string& name, const freeway::Polygon& p, std::vector<Keyframe> keys, Repeat repeat,
                   freeway::Vec2 pivot) {
    Obstacle o{name, p, {p}};
    o.motion = ObstacleMotion{std::move(keys), repeat, pivot};
    return o;
  };
  Scenario s;
  s.name = "moving-obstacles";
  s.bounds = {{0, 0}, {16, 6}};
  s.robot.polygon = scenes::rect(-0.2, -0.2, 0.2, 0.2);
  s.robot.pieces = {s.robot.polygon};
  s.start = {1, 1.5, 0};
  s.goal = {15, 1.5, 0};
  s.obstacles.push_back({"wall", scenes::rect(0, 3, 4.5, 3.4), {scenes::rect(0, 3, 4.5, 3.4)}});
  s.obstacles.push_back({"wall-2", scenes::rect(5.5, 3, 16, 3.4), {scenes::rect(5.5, 3, 16, 3.4)}});
  s.obstacles.push_back(moving("door", scenes::rect(4.5, 0, 5.5, 3), {{0, 0, 0, 0}, {4, 0, 0, 0}, {7, 0, 2.6, 0}},
                               Repeat::once, {5, 1.5}));
  s.obstacles.push_back(moving("bar", scenes::rect(9, 1.4, 11, 1.6), {{0, 0, 0, 0}, {8, 0, 0, 6.283185307179586}},
                               Repeat::loop, {10, 1.5}));
  s.obstacles.push_back(moving("block", scenes::rect(12.5, 3.8, 13.3, 4.6),
                               {{0, 0, 0, 0}, {3, 1.5, 0, 0.6}, {6, 2.5, 0.8, 0}}, Repeat::ping_pong, {12.9, 4.2}));
  FrameLayers f;
  f.scenario = &s;
  f.path = {{1, 1.5, 0}, {4, 1.5, 0}, {4, 1.5, 0}, {15, 1.5, 0}};
  f.trail = {{1, 1.5, 0}, {2.5, 1.5, 0}, {4, 1.5, 0}};
  f.robot_pose = freeway::Pose{4, 1.5, 0};
  f.time = 5.0;
  f.overlay_lines = overlay_lines({s.name, "hand", 5.0, 0.5, "running"});
  const fs::path dir = temp_dir("moving");
  fs::path out[2];
  int k = 0;
  for (const char* gl : {"osmesa", "egl"}) {
    RenderOptions o;
    o.width = 480;
    o.height = 270;
    o.gl = gl;
    Renderer r(o);
    out[k] = dir / (std::string("moving-") + gl + ".png");
    write_png(out[k].string(), r.render(f));
    ++k;
  }
  const Image a = read_png(out[0].string()), b = read_png(out[1].string());
  EXPECT_TRUE(a.pixels == b.pixels) << "EGL and OSMesa differ";
  expect_golden(out[0], "moving-obstacles");
  fs::remove_all(dir);
}
