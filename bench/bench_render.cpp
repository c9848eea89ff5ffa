// Frames per second of the renderer at 1280x720: render only (with and without 4x MSAA,
// whole and follow view), encode only (a still, and the follow view's moving frames), and
// render + encode through the ffmpeg pipe (whole and follow view), on a scene like the
// bundled ones (20 obstacles, C-obstacles, a roadmap, alternatives, a path, a moving robot).
//
// --frames=N (before Google Benchmark's own flags) runs each render-only benchmark for
// exactly N frames: the instructions of one frame are the difference between two counts,
//   LP_NUM_THREADS=0 valgrind --tool=callgrind build/bench/bench_render --frames=5 ...
// and the same with --frames=15, divided by 10 (docs/performance.md, "Rendering").

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "freeway/core/scenario.hpp"
#include "freeway/render/renderer.hpp"
#include "freeway/render/video.hpp"

using namespace freeway;
using namespace freeway::render;

namespace {

constexpr int kWidth = 1280, kHeight = 720;
constexpr int kClipFrames = 150;  // 5 s at 30 fps per iteration of the encoding benchmarks

Polygon regular(Vec2 c, double r, int n, double phase) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2.0 * std::numbers::pi * i / n;
    p.vertices.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return p;
}

/// A 40 x 24 m world: 16 convex obstacles and 4 L-shaped ones (two convex pieces
/// each), their C-obstacles for a 1 x 0.6 m robot (approximated by grown octagons),
/// a roadmap between the obstacles' grown corners, and a path with two alternatives.
struct BenchScene {
  Scenario scenario;
  std::vector<std::vector<Vec2>> cso;
  std::vector<std::pair<Vec2, Vec2>> roadmap;
  std::vector<Pose> path;
  std::vector<std::vector<Pose>> alternatives;

  BenchScene() {
    Scenario& s = scenario;
    s.name = "bench-20";
    s.bounds = {{0, 0}, {40, 24}};
    s.robot.polygon = Polygon{{{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}}};
    s.robot.pieces = {s.robot.polygon};
    s.start = {1.5, 1.5, 0};
    s.goal = {38.5, 22.5, 0};
    std::vector<Vec2> corners;
    for (int i = 0; i < 20; ++i) {
      const int gx = i % 5, gy = i / 5;
      const Vec2 c{4.0 + 8.0 * gx, 3.0 + 6.0 * gy};
      Obstacle ob;
      ob.name = "ob" + std::to_string(i);
      if (i % 5 == 2) {  // L shape: two rectangles
        ob.polygon = Polygon{{{c.x - 2, c.y - 1.5},
                              {c.x + 2, c.y - 1.5},
                              {c.x + 2, c.y - 0.5},
                              {c.x - 1, c.y - 0.5},
                              {c.x - 1, c.y + 1.5},
                              {c.x - 2, c.y + 1.5}}};
        ob.pieces = {Polygon{{{c.x - 2, c.y - 1.5}, {c.x + 2, c.y - 1.5}, {c.x + 2, c.y - 0.5}, {c.x - 2, c.y - 0.5}}},
                     Polygon{{{c.x - 2, c.y - 0.5}, {c.x - 1, c.y - 0.5}, {c.x - 1, c.y + 1.5}, {c.x - 2, c.y + 1.5}}}};
      } else {
        ob.polygon = regular(c, 1.4 + 0.2 * (i % 3), 3 + i % 6, 0.3 * i);
        ob.pieces = {ob.polygon};
      }
      s.obstacles.push_back(ob);
      const Polygon grown = regular(c, 2.6, 8, std::numbers::pi / 8);
      cso.push_back(grown.vertices);
      for (Vec2 v : grown.vertices) corners.push_back(v);
    }
    for (std::size_t i = 0; i < corners.size(); ++i) {
      for (std::size_t j = i + 1; j < corners.size(); ++j) {
        if (distance(corners[i], corners[j]) < 6.5) roadmap.push_back({corners[i], corners[j]});
      }
    }
    path = {{1.5, 1.5, 0}, {8, 6}, {16, 6}, {24, 12}, {32, 18}, {38.5, 22.5, 0}};
    alternatives = {{{1.5, 1.5, 0}, {8, 0.5}, {24, 0.5}, {36, 12}, {38.5, 22.5, 0}},
                    {{1.5, 1.5, 0}, {0.5, 12}, {16, 23}, {38.5, 22.5, 0}}};
  }

  /// Frame k of a 5 s run along the path: robot, trail, witness, contacts, overlay.
  FrameLayers frame(int k) const {
    FrameLayers f;
    f.scenario = &scenario;
    f.cso_rings = cso;
    f.roadmap = roadmap;
    f.path = path;
    f.alternatives = alternatives;
    const double t = double(k % kClipFrames) / (kClipFrames - 1);
    const Pose a = path[2], b = path[3];
    const Pose p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), 0.6 * t};
    f.trail = {path[0], path[1], a, p};
    f.robot_pose = p;
    f.clearance_witness = std::pair{p.position(), Vec2{p.x + 1.2, p.y - 1.0}};
    f.clearance = 1.5;
    f.contacts = {{p.x + 0.5, p.y + 0.3}};
    f.overlay_lines = overlay_lines({scenario.name, "visibility / a*", 5.0 * t, 1.5, "running"});
    return f;
  }
};

const BenchScene& scene() {
  static const BenchScene s;
  return s;
}

/// CPU time of the ffmpeg children reaped so far, milliseconds.
double children_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e3;
}

std::string clip_path() {
  return (std::filesystem::temp_directory_path() / ("freeway-bench-render-" + std::to_string(::getpid()) + ".mp4"))
      .string();
}

// Frames of a run: the static layers (world, C-obstacles, roadmap, path) stay the same
// and, with cache:1, are kept between frames; cache:0 redraws everything every frame.
void BM_Render(benchmark::State& state) {
  RenderOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.samples = int(state.range(0));
  o.cache_static = state.range(1) != 0;
  Renderer r(o);
  Image img;
  int k = 0;
  for (auto _ : state) {
    r.render_into(scene().frame(k++), img);
    benchmark::DoNotOptimize(img.pixels.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(r.info());
}

// Frames of the same run in the follow view: the camera moves with the robot, with the
// inset map of the whole world in the top right corner.
void BM_RenderFollow(benchmark::State& state) {
  RenderOptions o;
  o.width = kWidth;
  o.height = kHeight;
  Renderer r(o);
  Image img;
  int k = 0;
  for (auto _ : state) {
    FrameLayers f = scene().frame(k++);
    f.follow = true;
    r.render_into(f, img);
    benchmark::DoNotOptimize(img.pixels.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(r.info());
}

// One iteration: a 150-frame clip piped to ffmpeg, including waiting for the file.
// follow:0 repeats the first whole-view frame; follow:1 encodes the 150 frames of the
// follow view, rendered beforehand (the encoder's work on a moving picture: the baseline
// of BM_RenderEncode/follow:1).
void BM_EncodeOnly(benchmark::State& state) {
  Renderer r(kWidth, kHeight);
  const bool follow = state.range(0) != 0;
  std::vector<Image> frames;
  for (int k = 0; k < (follow ? kClipFrames : 1); ++k) {
    FrameLayers f = scene().frame(k);
    f.follow = follow;
    frames.push_back(r.render(f));
  }
  const std::string out = clip_path();
  const double c0 = children_cpu_ms();
  for (auto _ : state) {
    VideoWriter video(out, kWidth, kHeight);
    for (int k = 0; k < kClipFrames; ++k) video.write(frames[std::size_t(k) % frames.size()]);
    video.close();
  }
  std::filesystem::remove(out);
  state.SetItemsProcessed(state.iterations() * kClipFrames);
  state.counters["ffmpeg_cpu_ms/frame"] = (children_cpu_ms() - c0) / double(state.iterations() * kClipFrames);
}

// One iteration: 150 frames rendered with 4x MSAA and piped to ffmpeg, to a finished file;
// follow:1 in the follow view.
void BM_RenderEncode(benchmark::State& state) {
  Renderer r(kWidth, kHeight);
  const bool follow = state.range(0) != 0;
  Image img;
  const std::string out = clip_path();
  const double c0 = children_cpu_ms();
  for (auto _ : state) {
    VideoWriter video(out, kWidth, kHeight);
    for (int k = 0; k < kClipFrames; ++k) {
      FrameLayers f = scene().frame(k);
      f.follow = follow;
      r.render_into(f, img);
      video.write(std::move(img));  // img gets an earlier frame's buffer back
    }
    video.close();
  }
  std::filesystem::remove(out);
  state.SetItemsProcessed(state.iterations() * kClipFrames);
  state.counters["ffmpeg_cpu_ms/frame"] = (children_cpu_ms() - c0) / double(state.iterations() * kClipFrames);
  state.SetLabel(r.info());
}
/// Frames per render-only benchmark from --frames=N (0: Google Benchmark decides), removed
/// from the arguments.
int take_frames_flag(int& argc, char** argv) {
  int frames = 0;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--frames=", 9) == 0) {
      char* end = nullptr;
      const long n = std::strtol(argv[i] + 9, &end, 10);
      if (*end != '\0' || n < 1 || n > 1000000) {
        std::fprintf(stderr, "bench_render: --frames needs a whole number from 1 to 1000000, got \"%s\"\n",
                     argv[i] + 9);
        std::exit(2);
      }
      frames = int(n);
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = take_frames_flag(argc, argv);
  auto render_only = [frames](benchmark::internal::Benchmark* b) {
    b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
    if (frames > 0) b->Iterations(frames);
  };
  render_only(benchmark::RegisterBenchmark("BM_Render", BM_Render)
                  ->ArgNames({"samples", "cache"})
                  ->ArgsProduct({{1, 4}, {0, 1}}));
  render_only(benchmark::RegisterBenchmark("BM_RenderFollow", BM_RenderFollow));
  benchmark::RegisterBenchmark("BM_EncodeOnly", BM_EncodeOnly)
      ->ArgName("follow")
      ->Arg(0)
      ->Arg(1)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->Iterations(2)
      ->MeasureProcessCPUTime();
  benchmark::RegisterBenchmark("BM_RenderEncode", BM_RenderEncode)
      ->ArgName("follow")
      ->Arg(0)
      ->Arg(1)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->Iterations(3)
      ->MeasureProcessCPUTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
