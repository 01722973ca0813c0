// Files a run writes, written so that nothing is lost or corrupted: every
// write is checked, files are created without following symbolic links, whole
// files are replaced atomically (temporary, fsync, rename), and an out
// directory is held by one run at a time (flock on <out>/.quadsim.lock).
//
// What throws: OutputError when a write fails (disk full, I/O error, a
// symbolic link where an output goes); the run stops and quadsim exits 6.
// InputError when the out directory is unusable or held by another run
// (exit 2, before anything else is written).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace quadsim::app {

// An output could not be written; the message names the file and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The lock file's name inside an out directory; it holds the holder's pid.
inline constexpr const char* kLockFileName = ".quadsim.lock";

// Exclusive hold on an out directory for the life of the object. Creates the
// directory (and its parents); throws InputError when it is not a usable
// directory, contains a symbolic link, or another process holds it (naming
// that process's pid).
class OutDirLock {
 public:
  explicit OutDirLock(const std::filesystem::path& dir);
  ~OutDirLock();
  OutDirLock(OutDirLock&& other) noexcept;
  OutDirLock& operator=(OutDirLock&&) = delete;
  OutDirLock(const OutDirLock&) = delete;
  OutDirLock& operator=(const OutDirLock&) = delete;

 private:
  int fd_ = -1;
};

// Replaces file by a complete copy of text: a temporary beside it (created
// O_EXCL, never through a link), written, fsynced, renamed over file, and the
// directory fsynced. A symbolic link at file is an error; on any failure the
// old file is untouched and the temporary removed. Throws OutputError.
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

// Creates or truncates file, never through a link, and writes bytes, checked
// but not synced (PNG frames: many, each cheap to lose). Throws OutputError.
void write_file(const std::filesystem::path& file, std::string_view bytes);

// A file written in appended pieces (the CSV log), each piece either wholly in
// the file or not at all: a failed write cuts the file back to the end of the
// last whole piece, then throws OutputError. Created (truncated) without
// following a symbolic link; only a regular file is accepted.
class AppendFile {
 public:
  explicit AppendFile(const std::filesystem::path& file);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void append(std::string_view piece);
  // fsync; throws OutputError.
  void sync();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  long long size_ = 0;  // bytes of whole pieces
};

// Writes bytes to fd until all are written (retrying EINTR and short writes);
// false with errno set on failure.
bool write_all(int fd, const void* data, std::size_t size);

}  // namespace quadsim::app
