#pragma once
/// MP4 video through an ffmpeg child process, and frame timing for trajectories.

#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "freeway/render/image.hpp"

namespace freeway::render {

/// Video output failed: ffmpeg missing (the message names the Debian package `ffmpeg`),
/// could not be started, or exited with an error (its message is included).
class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How the video is encoded.
struct VideoOptions {
  double fps = 30.0;                ///< frames per second of the output
  std::string ffmpeg = "ffmpeg";    ///< executable: a name looked up on PATH, or a path
  std::string preset = "veryfast";  ///< libx264 preset
};

/// Writes RGB frames to an H.264 MP4 file by piping raw video into
///   ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i -
///          -c:v libx264 -pix_fmt yuv420p -preset veryfast out.mp4
/// (odd sizes are padded to even ones). Frames are handed to a background thread, so
/// write() returns while the previous frame is still being piped. Broken pipes do not
/// raise SIGPIPE in the calling process: they surface as VideoError.
class VideoWriter {
 public:
  /// Starts ffmpeg. Throws VideoError when the executable is not found or cannot be
  /// started, or the size or fps is invalid.
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  /// Finishes the video like close(), but never throws.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  /// Moves the running encoder; the moved-from writer only accepts close() and frames().
  VideoWriter(VideoWriter&&) noexcept;
  /// Finishes this writer's video (never throwing), then takes over `other`'s.
  VideoWriter& operator=(VideoWriter&&) noexcept;

  /// Queues one frame (rows top to bottom, exactly width x height). Throws VideoError
  /// when ffmpeg has stopped accepting input or the size differs.
  void write(const Image& frame);
  /// The same, taking the frame's pixels instead of copying them: `frame` is left with a
  /// buffer from an earlier frame (or none), to render the next frame into.
  void write(Image&& frame);
  /// Flushes, waits for ffmpeg to finish the file and throws VideoError when it failed.
  /// Further calls do nothing.
  void close();

  /// Frames accepted by write() so far.
  std::size_t frames() const;
  /// The output file.
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The full path of an executable: `name` itself when it contains a '/', else the first
/// match on PATH; none when not found or not executable.
std::optional<std::string> find_executable(const std::string& name);

/// One video frame of a trajectory sampled every `dt` seconds.
struct FrameSample {
  std::size_t frame = 0;   ///< video frame number, from 0
  double time = 0.0;       ///< simulated time shown, frame / fps, seconds
  std::size_t sample = 0;  ///< trajectory sample nearest to `time`
};

/// Number of video frames for `duration` seconds of simulated time at `fps`:
/// floor(duration * fps) + 1 (frame 0 shows t = 0; a tolerance of 1e-9 frames absorbs
/// rounding, so 2 s at 30 fps gives 61 frames). 0 when duration < 0.
std::size_t video_frame_count(double duration, double fps);

/// Decimates a trajectory of `samples` poses taken every `dt` seconds (duration
/// (samples - 1) * dt) into video frames at `fps` frames per simulated second:
/// video_frame_count(duration, fps) frames at times k / fps, each with the nearest
/// sample. Empty when samples == 0; throws std::invalid_argument when dt <= 0 or fps <= 0.
std::vector<FrameSample> frame_schedule(std::size_t samples, double dt, double fps = 30.0);

/// The file name of PNG frame `index` in `dir`: dir/frame_000042.png (6 digits, more
/// when needed).
std::string frame_path(const std::string& dir, std::size_t index);

}  // namespace freeway::render
