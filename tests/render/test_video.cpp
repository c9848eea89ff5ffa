#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "freeway/render/renderer.hpp"
#include "freeway/render/video.hpp"
#include "support_scenes.hpp"

using namespace freeway;
using namespace freeway::render;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("freeway-render-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string run(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  return out;
}

/// PATH set to `value` for the scope.
struct ScopedPath {
  std::string saved;
  explicit ScopedPath(const std::string& value) : saved(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", value.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", saved.c_str(), 1); }
};

}  // namespace

TEST(FrameSchedule, FrameCountIsFloorOfDurationTimesFpsPlusOne) {
  EXPECT_EQ(video_frame_count(2.0, 30.0), 61u);
  EXPECT_EQ(video_frame_count(0.0, 30.0), 1u);
  EXPECT_EQ(video_frame_count(1.02, 30.0), 31u);
  EXPECT_EQ(video_frame_count(-1.0, 30.0), 0u);
  // (121 - 1) / 60 s is not exactly 2 in floating point, still 61 frames.
  EXPECT_EQ(frame_schedule(121, 1.0 / 60.0, 30.0).size(), 61u);
}

TEST(FrameSchedule, PicksTheNearestSample) {
  const auto frames = frame_schedule(201, 0.01, 30.0);
  ASSERT_EQ(frames.size(), 61u);
  EXPECT_EQ(frames[0].sample, 0u);
  EXPECT_EQ(frames[1].sample, 3u);  // t = 0.0333
  EXPECT_EQ(frames[2].sample, 7u);  // t = 0.0667
  EXPECT_EQ(frames[30].sample, 100u);
  EXPECT_EQ(frames[60].sample, 200u);
  EXPECT_DOUBLE_EQ(frames[60].time, 2.0);
  EXPECT_EQ(frames[60].frame, 60u);
  // Coarser sampling than the video: samples repeat.
  const auto slow = frame_schedule(3, 0.5, 4.0);
  ASSERT_EQ(slow.size(), 5u);
  EXPECT_EQ(slow[1].sample, 1u);  // t = 0.25 rounds half up to 0.5
  EXPECT_EQ(slow[4].sample, 2u);
  EXPECT_TRUE(frame_schedule(0, 0.01).empty());
  EXPECT_EQ(frame_schedule(1, 0.01).size(), 1u);
  EXPECT_THROW(frame_schedule(10, 0.0), std::invalid_argument);
}

TEST(FramePath, NumbersFramesWithSixDigits) {
  EXPECT_EQ(frame_path("/tmp/x", 42), "/tmp/x/frame_000042.png");
  EXPECT_EQ(frame_path("out", 1234567), "out/frame_1234567.png");
}

// ffmpeg and ffprobe are installed by scripts/deps with the rest of the dependencies.
constexpr const char* kNoFfmpeg =
    "ffmpeg or ffprobe not found on PATH: install the Debian package ffmpeg (scripts/deps)";

// Frames written by copy and handed over (alternately) all reach the file.
TEST(VideoWriter, VideoHasTheExpectedFrameCountAndDuration) {
  ASSERT_TRUE(find_executable("ffmpeg") && find_executable("ffprobe")) << kNoFfmpeg;
  const fs::path dir = temp_dir("video");
  const std::string out = (dir / "run.mp4").string();
  const Scenario s = scenes::test_scenario();
  Renderer r(192, 108);
  // 2 s of trajectory sampled at 100 Hz -> 61 frames at 30 fps.
  std::vector<Pose> trajectory;
  for (int i = 0; i <= 200; ++i) trajectory.push_back({1 + 0.09 * i, 9, 0});
  const auto schedule = frame_schedule(trajectory.size(), 0.01, 30.0);
  {
    VideoWriter video(out, r.width(), r.height(), {.fps = 30.0});
    FrameLayers f;
    f.scenario = &s;
    Image img;
    for (const FrameSample& fs : schedule) {
      f.robot_pose = trajectory[fs.sample];
      f.trail.assign(trajectory.begin(), trajectory.begin() + fs.sample + 1);
      r.render_into(f, img);
      if (fs.frame % 2) {
        video.write(img);
      } else {
        // Handed over: img gets an earlier frame's buffer (or none) to render into.
        video.write(std::move(img));
        EXPECT_TRUE(img.pixels.empty() || img.pixels.size() == std::size_t(r.width()) * r.height() * 3);
      }
    }
    EXPECT_EQ(video.frames(), 61u);
    video.close();
  }
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 "
          "-show_entries stream=nb_read_frames,duration -of csv=p=0 '" +
          out + "'");
  // "duration,nb_read_frames"
  double duration = 0;
  int frames = 0;
  ASSERT_EQ(std::sscanf(probe.c_str(), "%lf,%d", &duration, &frames), 2) << probe;
  EXPECT_EQ(frames, 61);
  EXPECT_NEAR(duration, 61.0 / 30.0, 1.0 / 30.0);
  fs::remove_all(dir);
}

// Each frame reaches the file with its own pixels, though the writer reuses its buffers
// (lent to the pipe until ffmpeg has read them) and the caller renders into the ones it
// gets back at once: 90 small frames, each one flat colour, many of them in the pipe at a
// time, by move and by copy. Decoded again, every frame has its colour (x264 keeps flat
// colours within a few levels).
TEST(VideoWriter, EveryFrameKeepsItsPixelsWhileBuffersAreReused) {
  ASSERT_TRUE(find_executable("ffmpeg")) << kNoFfmpeg;
  const fs::path dir = temp_dir("reuse");
  const std::string out = (dir / "flat.mp4").string();
  constexpr int kW = 64, kH = 48, kFrames = 90;
  auto colour = [](int k) { return std::array<int, 3>{(k * 37) % 200 + 20, (k * 91) % 200 + 20, (k * 53) % 200 + 20}; };
  {
    VideoWriter video(out, kW, kH, {.fps = 30.0});
    Image img;
    for (int k = 0; k < kFrames; ++k) {
      img.width = kW;
      img.height = kH;
      img.pixels.resize(std::size_t(kW) * kH * 3);
      const auto c = colour(k);
      for (std::size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = std::uint8_t(c[i % 3]);
      if (k % 3 == 2) {
        video.write(img);
      } else {
        video.write(std::move(img));
      }
    }
    video.close();
  }
  const std::string raw = (dir / "flat.rgb").string();
  run("ffmpeg -v error -y -i '" + out + "' -f rawvideo -pix_fmt rgb24 '" + raw + "'");
  std::FILE* f = std::fopen(raw.c_str(), "rb");
  ASSERT_NE(f, nullptr) << "ffmpeg did not decode " << out;
  std::vector<std::uint8_t> px(std::size_t(kW) * kH * 3);
  int frames = 0;
  while (std::fread(px.data(), 1, px.size(), f) == px.size()) {
    const auto c = colour(frames);
    const std::size_t centre = (std::size_t(kH / 2) * kW + kW / 2) * 3;
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(int(px[centre + ch]), c[ch], 6) << "frame " << frames << " channel " << ch;
    }
    ++frames;
  }
  std::fclose(f);
  EXPECT_EQ(frames, kFrames);
  fs::remove_all(dir);
}

TEST(VideoWriter, OddSizesArePadded) {
  ASSERT_TRUE(find_executable("ffmpeg") && find_executable("ffprobe")) << kNoFfmpeg;
  const fs::path dir = temp_dir("odd");
  const std::string out = (dir / "odd.mp4").string();
  {
    VideoWriter video(out, 75, 41, {.fps = 10.0});
    for (int i = 0; i < 5; ++i) video.write(Image(75, 41, {uint8_t(i * 50), 0, 0}));
    video.close();
  }
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 "
          "-show_entries stream=nb_read_frames,width,height -of csv=p=0 '" +
          out + "'");
  EXPECT_EQ(probe, "76,42,5\n");
  fs::remove_all(dir);
}

TEST(VideoWriter, MissingFfmpegNamesTheDebianPackage) {
  const fs::path empty = temp_dir("empty-path");
  {
    ScopedPath path(empty.string());
    try {
      VideoWriter video((empty / "x.mp4").string(), 64, 64);
      FAIL() << "expected VideoError";
    } catch (const VideoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("ffmpeg"), std::string::npos) << what;
      EXPECT_NE(what.find("apt-get install ffmpeg"), std::string::npos) << what;
      EXPECT_NE(what.find("x.mp4"), std::string::npos) << what;
    }
  }
  VideoOptions o;
  o.ffmpeg = "/nonexistent/bin/ffmpeg";
  EXPECT_THROW(VideoWriter((empty / "y.mp4").string(), 64, 64, o), VideoError);
  // The caller carries on: rendering still works.
  Renderer r(64, 64);
  EXPECT_EQ(r.render({}).width, 64);
  fs::remove_all(empty);
}

TEST(VideoWriter, FfmpegFailureIsReportedWithoutKillingTheProcess) {
  ASSERT_TRUE(find_executable("ffmpeg")) << kNoFfmpeg;
  bool thrown = false;
  try {
    VideoWriter video("/nonexistent-folder/out.mp4", 320, 240);
    const Image img(320, 240, {10, 20, 30});
    for (int i = 0; i < 200; ++i) video.write(img);  // ffmpeg quits: the pipe breaks
    video.close();
  } catch (const VideoError& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/out.mp4"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
}

TEST(VideoWriter, CanBeMovedWhileRunning) {
  ASSERT_TRUE(find_executable("ffmpeg") && find_executable("ffprobe")) << kNoFfmpeg;
  const fs::path dir = temp_dir("move");
  std::optional<VideoWriter> holder;
  {
    VideoWriter video((dir / "m.mp4").string(), 64, 48, {.fps = 10.0});
    video.write(Image(64, 48, {200, 0, 0}));
    holder.emplace(std::move(video));
    EXPECT_EQ(video.frames(), 0u);
    video.close();  // no-op on the moved-from writer
  }
  holder->write(Image(64, 48, {0, 200, 0}));
  EXPECT_EQ(holder->frames(), 2u);
  holder->close();
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 "
          "-show_entries stream=nb_read_frames -of csv=p=0 '" +
          (dir / "m.mp4").string() + "'");
  EXPECT_EQ(probe, "2\n");
  fs::remove_all(dir);
}

TEST(VideoWriter, RejectsFramesOfTheWrongSize) {
  ASSERT_TRUE(find_executable("ffmpeg")) << kNoFfmpeg;
  const fs::path dir = temp_dir("size");
  VideoWriter video((dir / "s.mp4").string(), 64, 48);
  EXPECT_THROW(video.write(Image(32, 32)), VideoError);
  video.write(Image(64, 48));
  video.close();
  EXPECT_TRUE(fs::exists(dir / "s.mp4"));
  fs::remove_all(dir);
}
