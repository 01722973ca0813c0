#include "app/outputs/output_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/input_error.h"

namespace quadsim::app {
namespace {

constexpr const char* kOutOption = "--out";
constexpr mode_t kFileMode = 0644;

std::string why() { return std::strerror(errno); }

OutputError output_error(const std::filesystem::path& file, const std::string& what) {
  return OutputError("cannot write '" + file.string() + "': " + what);
}

// Opens the directory an output goes into, refusing a link in its place.
int open_parent(const std::filesystem::path& file) {
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw output_error(file, "its directory cannot be opened (" + why() + ")");
  return fd;
}

// A symbolic link (or anything but a regular file) where an output goes is an error.
void refuse_non_regular(int dir_fd, const std::filesystem::path& file) {
  struct stat st {};
  if (::fstatat(dir_fd, file.filename().c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return;  // absent: fine
  if (S_ISLNK(st.st_mode)) throw output_error(file, "it is a symbolic link (quadsim does not write through links)");
  if (!S_ISREG(st.st_mode)) throw output_error(file, "it exists and is not a regular file");
}

}  // namespace

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = EIO;
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

OutDirLock::OutDirLock(const std::filesystem::path& dir) {
  const std::string where = "'" + dir.string() + "'";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw input_error("command line", kOutOption, where + ": cannot create the out directory (" + ec.message() + ")");
  if (!std::filesystem::is_directory(dir, ec))
    throw input_error("command line", kOutOption, where + ": not a directory");
  // A link planted among the outputs would redirect a write elsewhere: refuse the directory.
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_symlink(ec))
      throw input_error("command line", kOutOption,
                        where + ": contains the symbolic link '" + entry.path().filename().string() +
                            "'; quadsim writes only regular files there");
  const std::filesystem::path lock = dir / kLockFileName;
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, kFileMode);
  if (fd_ < 0) throw input_error("command line", kOutOption, where + ": cannot write into it (" + why() + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    {
      std::ifstream in(lock);
      std::getline(in, holder);
    }
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw input_error("command line", kOutOption,
                        where + ": another quadsim run (pid " + (holder.empty() ? "unknown" : holder) +
                            ") is writing into it");
    throw input_error("command line", kOutOption, where + ": cannot lock it (" + std::string(std::strerror(err)) + ")");
  }
  // The holder's pid, for the message a second run gives.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || !write_all(fd_, pid.data(), pid.size())) {
    const std::string reason = why();
    ::close(fd_);
    fd_ = -1;
    throw input_error("command line", kOutOption, where + ": cannot write into it (" + reason + ")");
  }
}

OutDirLock::OutDirLock(OutDirLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

OutDirLock::~OutDirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock; the file stays (removing it would race a waiting run)
}

void write_file_atomically(const std::filesystem::path& file, std::string_view text) {
  const int dir_fd = open_parent(file);
  const std::string name = file.filename().string();
  // Unique per process, so two writers never share a temporary.
  const std::string tmp = "." + name + "." + std::to_string(::getpid()) + ".tmp";
  const std::filesystem::path tmp_path = file.parent_path() / tmp;
  auto fail = [&](const std::string& what) {
    const std::string reason = what + " (" + why() + ")";
    ::unlinkat(dir_fd, tmp.c_str(), 0);
    ::close(dir_fd);
    return output_error(file, reason);
  };
  try {
    refuse_non_regular(dir_fd, file);
  } catch (...) {
    ::close(dir_fd);
    throw;
  }
  ::unlinkat(dir_fd, tmp.c_str(), 0);  // a stale temporary of a crashed run (or a link): removed, never followed
  const int fd = ::openat(dir_fd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, kFileMode);
  if (fd < 0) throw fail("cannot create a temporary");
  const bool written = write_all(fd, text.data(), text.size()) && ::fsync(fd) == 0;
  const int write_errno = errno;
  if (::close(fd) != 0 || !written) {
    if (!written) errno = write_errno;
    throw fail("writing it failed");
  }
  if (::renameat(dir_fd, tmp.c_str(), dir_fd, name.c_str()) != 0) throw fail("renaming the temporary failed");
  // The rename itself is durable only once the directory is synced.
  if (::fsync(dir_fd) != 0) {
    const std::string reason = why();
    ::close(dir_fd);
    throw output_error(file, "syncing its directory failed (" + reason + ")");
  }
  ::close(dir_fd);
}

void write_file(const std::filesystem::path& file, std::string_view bytes) {
  AppendFile out(file);
  out.append(bytes);
}

AppendFile::AppendFile(const std::filesystem::path& file) : path_(file) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, kFileMode);
  if (fd_ < 0) {
    if (errno == ELOOP) throw output_error(file, "it is a symbolic link (quadsim does not write through links)");
    throw output_error(file, "cannot create it (" + why() + ")");
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw output_error(file, "it is not a regular file");
  }
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(std::string_view piece) {
  if (write_all(fd_, piece.data(), piece.size())) {
    size_ += static_cast<long long>(piece.size());
    return;
  }
  const std::string reason = why();
  // Cut a partly written piece off, so the file ends with a whole one.
  if (::ftruncate(fd_, size_) != 0 || ::lseek(fd_, size_, SEEK_SET) < 0)
    throw output_error(path_, reason + "; its last piece may be cut (" + why() + ")");
  throw output_error(path_, reason);
}

void AppendFile::sync() {
  if (::fsync(fd_) != 0) throw output_error(path_, "fsync failed (" + why() + ")");
}

}  // namespace quadsim::app
