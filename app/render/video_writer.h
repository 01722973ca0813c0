// Streams RGBA frames to an ffmpeg process that encodes H.264 (yuv420p) MP4.
//
// ffmpeg is started with posix_spawnp and an argument vector, never through a
// shell, so any path is safe, in its own process group (a terminal's Ctrl-C
// reaches quadsim, which then ends the stream properly). Its stderr goes to a
// log file next to the video (<video>.ffmpeg.log). SIGPIPE is ignored
// process-wide once a writer exists, so a dying ffmpeg shows up as a write
// error, not a killed process. An ffmpeg that takes no frame for
// kFrameDeadline_s, or does not finish within kFinishDeadline_s of the end of
// the stream, is killed and reported as a VideoError.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <sys/types.h>

#include "app/render/image.h"

namespace quadsim::render {

// Longest wait for ffmpeg to take one frame (ultrafast x264 takes milliseconds).
inline constexpr double kFrameDeadline_s = 10.0;
// Longest wait for ffmpeg to finish the file once the stream ends (+faststart rewrites it once).
inline constexpr double kFinishDeadline_s = 60.0;

// ffmpeg is missing, could not start, or failed; the message says which and why.
class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VideoSettings {
  std::filesystem::path file;      // the MP4 to write (overwritten)
  int width = 640;                 // even, as yuv420p needs
  int height = 480;
  double fps = 30.0;
  std::string ffmpeg = "ffmpeg";   // a name looked up in PATH, or a path
};

class VideoWriter {
 public:
  // Starts ffmpeg; throws VideoError when it cannot be started.
  explicit VideoWriter(const VideoSettings& settings);
  // Closes the pipe and reaps ffmpeg (errors are lost: call close() to see them).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Throws VideoError when ffmpeg has died (broken pipe) or the size is wrong.
  void write(const Image& frame);
  // Ends the stream and waits for ffmpeg; throws VideoError on a non-zero exit.
  void close();

  int frames_written() const { return frames_; }
  const std::filesystem::path& log_file() const { return log_; }

 private:
  std::string failure(const std::string& what) const;
  // Kills ffmpeg's process group and reaps it.
  void kill_ffmpeg();

  VideoSettings settings_;
  std::filesystem::path log_;
  pid_t pid_ = -1;
  int fd_ = -1;
  int frames_ = 0;
};

}  // namespace quadsim::render
