// Headless Chromium as a child process, for tests of the HTML report: its DOM
// after the page ran (--dump-dom) or a screenshot, under a deadline.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace quadsim::test {

inline constexpr const char* kChromium = "/usr/bin/chromium";
// Software WebGL, no sandbox (tests run as root): the flags ../shared/REFERENCE.md found to work headless.
inline const std::vector<std::string> kChromiumFlags = {
    "--headless=new", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
    "--hide-scrollbars", "--mute-audio", "--no-first-run", "--disable-extensions"};

struct ChromiumResult {
  bool started = false;
  bool timed_out = false;
  int exit_code = -1;
  double wall_s = 0.0;
};

// Runs chromium with the flags above, extra args and url; stdout to stdout_file,
// stderr to stderr_file; killed (its process group) after deadline_s.
inline ChromiumResult run_chromium(const std::vector<std::string>& args, const std::string& url,
                                   const std::filesystem::path& stdout_file, const std::filesystem::path& stderr_file,
                                   const std::filesystem::path& profile_dir, double deadline_s) {
  std::vector<std::string> argv_s = {kChromium};
  argv_s.insert(argv_s.end(), kChromiumFlags.begin(), kChromiumFlags.end());
  argv_s.push_back("--user-data-dir=" + profile_dir.string());  // a fresh profile: no state between tests
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  argv_s.push_back(url);
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);  // its own group: the deadline kills its helpers too
  posix_spawnattr_setpgroup(&attr, 0);
  ChromiumResult r;
  pid_t pid = -1;
  const auto start = std::chrono::steady_clock::now();
  r.started = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ) == 0;
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (!r.started) return r;
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() - start > std::chrono::duration<double>(deadline_s)) {
      ::kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace quadsim::test
