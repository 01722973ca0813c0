// The real quadsim binary as a child process, for tests of what a user sees:
// exit codes, stderr, signals, files left behind.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace quadsim::test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// A running quadsim; stdout and stderr go to files under capture_dir.
class QuadsimProcess {
 public:
  // stdout_file: where stdout goes instead of capture_dir/stdout.txt (e.g. /dev/full);
  // extra_env: NAME=VALUE entries added to (or replacing in) the test's environment.
  QuadsimProcess(const std::vector<std::string>& args, const std::filesystem::path& capture_dir,
                 const std::filesystem::path& stdout_file = {}, const std::vector<std::string>& extra_env = {})
      : out_file_(stdout_file.empty() ? capture_dir / "stdout.txt" : stdout_file), err_file_(capture_dir / "stderr.txt") {
    std::vector<std::string> argv_s = {QUADSIM_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> env_s = extra_env;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry = *e;
      const std::string name = entry.substr(0, entry.find('='));
      const bool replaced = std::any_of(extra_env.begin(), extra_env.end(),
                                        [&](const std::string& x) { return x.substr(0, x.find('=')) == name; });
      if (!replaced) env_s.push_back(entry);
    }
    std::vector<char*> envp;
    for (std::string& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~QuadsimProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  QuadsimProcess(const QuadsimProcess&) = delete;
  QuadsimProcess& operator=(const QuadsimProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }
  // Waits for the exit; the raw waitpid status.
  int wait() {
    if (!reaped_) {
      while (waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
      }
      reaped_ = true;
    }
    return status_;
  }
  std::string out() const { return read_text(out_file_); }
  std::string err() const { return read_text(err_file_); }

 private:
  std::filesystem::path out_file_, err_file_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

// Polls until done() or timeout_s; whether done() became true.
inline bool wait_until(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

// A small tmpfs mounted on dir for the life of the object (needs root), to
// fill a disk for real; unmounted in the destructor.
class SmallDisk {
 public:
  SmallDisk(const std::filesystem::path& dir, const std::string& options) : dir_(dir) {
    std::filesystem::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  bool mounted() const { return mounted_; }
  // Remounts read-only (for an unusable out directory).
  bool make_read_only() {
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0;
  }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
};

// Fills the file system holding dir, leaving nothing free.
inline void fill_disk(const std::filesystem::path& dir) {
  std::ofstream filler(dir / "filler", std::ios::binary);
  const std::string block(4096, 'x');
  for (int i = 0; i < 1 << 20 && filler; ++i) filler.write(block.data(), static_cast<std::streamsize>(block.size()));
  filler.flush();
}

inline long line_count(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

// Every line of a CSV has the header's number of fields, and the file ends with a newline.
inline bool csv_rows_whole(const std::string& text) {
  if (text.empty() || text.back() != '\n') return false;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  while (std::getline(in, line))
    if (std::count(line.begin(), line.end(), ',') != fields || line.empty()) return false;
  return true;
}

}  // namespace quadsim::test
