#include "app/render/video_writer.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace quadsim::render {
namespace {

constexpr std::size_t kLogTailChars = 400;
// How often close() looks at a finishing ffmpeg.
constexpr auto kWaitPoll = std::chrono::milliseconds(20);

int milliseconds_until(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return static_cast<int>(std::max<long long>(0, left.count()));
}

std::string fps_text(double fps) {
  std::ostringstream s;
  s.precision(10);
  s << fps;
  return s.str();
}

std::string tail(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() > kLogTailChars) text = "..." + text.substr(text.size() - kLogTailChars);
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

}  // namespace

VideoWriter::VideoWriter(const VideoSettings& settings) : settings_(settings) {
  if (settings.width % 2 != 0 || settings.height % 2 != 0)
    throw VideoError("video size " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                     " must be even in both directions for yuv420p");
  std::signal(SIGPIPE, SIG_IGN);
  log_ = settings.file;
  log_ += ".ffmpeg.log";

  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) throw VideoError(std::string("cannot create a pipe: ") + std::strerror(errno));
  const std::string size = std::to_string(settings.width) + "x" + std::to_string(settings.height);
  const std::string rate = fps_text(settings.fps);
  std::vector<std::string> args = {settings.ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size, "-r", rate, "-i", "-",
                                   "-an", "-c:v", "libx264", "-preset", "ultrafast", "-pix_fmt", "yuv420p",
                                   "-movflags", "+faststart", "-f", "mp4", "--", settings.file.string()};
  // "--" ends the options: a file name starting with '-' is still a file name.
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  // Open ffmpeg's log here: a failed open inside posix_spawn would read as "no ffmpeg".
  const int log_fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (log_fd < 0) {
    const std::string why = std::strerror(errno);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw VideoError("cannot write next to the video file " + settings.file.string() + ": " + log_.string() + ": " +
                     why);
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = posix_spawnp(&pid_, settings.ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  ::close(log_fd);
  ::close(pipe_fds[0]);
  if (rc != 0) {
    ::close(pipe_fds[1]);
    pid_ = -1;
    throw VideoError("cannot start ffmpeg '" + settings.ffmpeg + "': " + std::strerror(rc) +
                     (rc == ENOENT ? " (install ffmpeg, or set video.ffmpeg to its path)" : ""));
  }
  fd_ = pipe_fds[1];
  // Non-blocking, so a stalled ffmpeg is noticed (poll with a deadline) rather than waited on forever.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

void VideoWriter::kill_ffmpeg() {
  if (pid_ < 0) return;
  ::kill(-pid_, SIGKILL);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (const VideoError&) {
  }
}

std::string VideoWriter::failure(const std::string& what) const {
  const std::string log = tail(log_);
  return "ffmpeg '" + settings_.ffmpeg + "' " + what + " writing '" + settings_.file.string() + "'" +
         (log.empty() ? "" : ": " + log);
}

void VideoWriter::write(const Image& frame) {
  if (fd_ < 0) throw VideoError("video '" + settings_.file.string() + "' is already closed");
  if (frame.width != settings_.width || frame.height != settings_.height)
    throw VideoError("frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     " for a video of " + std::to_string(settings_.width) + "x" + std::to_string(settings_.height));
  const std::uint8_t* p = frame.rgba.data();
  std::size_t left = frame.rgba.size();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(kFrameDeadline_s));
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd pfd{fd_, POLLOUT, 0};
      const int ready = ::poll(&pfd, 1, milliseconds_until(deadline));
      if (ready == 0) {
        ::close(fd_);
        fd_ = -1;
        kill_ffmpeg();
        throw VideoError(failure("took no input for " + std::to_string(static_cast<int>(kFrameDeadline_s)) +
                                 " s and was killed, after " + std::to_string(frames_) + " frames"));
      }
      continue;  // writable, hung up (the write then says EPIPE) or interrupted
    }
    if (n < 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      int status = 0;
      waitpid(pid_, &status, 0);
      pid_ = -1;
      throw VideoError(failure(std::string("stopped (") + std::strerror(err) + ") after " +
                               std::to_string(frames_) + " frames"));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoWriter::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ < 0) return;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(kFinishDeadline_s));
  pid_t r;
  while ((r = waitpid(pid_, &status, WNOHANG)) == 0 || (r < 0 && errno == EINTR)) {
    if (std::chrono::steady_clock::now() >= deadline) {
      kill_ffmpeg();
      throw VideoError(failure("did not finish within " + std::to_string(static_cast<int>(kFinishDeadline_s)) +
                               " s of the end of the stream and was killed"));
    }
    std::this_thread::sleep_for(kWaitPoll);
  }
  pid_ = -1;
  if (r < 0) throw VideoError(failure("could not be waited for"));
  if (WIFSIGNALED(status)) throw VideoError(failure("was killed by signal " + std::to_string(WTERMSIG(status))));
  if (WEXITSTATUS(status) != 0) throw VideoError(failure("exited with status " + std::to_string(WEXITSTATUS(status))));
  std::error_code ignored;
  if (std::filesystem::file_size(log_, ignored) == 0) std::filesystem::remove(log_, ignored);  // nothing to say
}

}  // namespace quadsim::render
