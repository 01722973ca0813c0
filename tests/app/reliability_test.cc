// Nothing a run writes is lost or corrupted (issue 13.4): full disks, signals,
// two runs into one directory, planted symbolic links, output paths, stuck
// child processes and unusable out directories, each through the real quadsim
// binary where a user would meet it. Disks are filled for real (a small tmpfs;
// the tests run as root, as CI does).
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "app/outputs/output_file.h"
#include "app/render/image.h"
#include "app/render/video_writer.h"
#include "app/run/run_common.h"
#include "core/input_error.h"
#include "quadsim_process.h"
#include "test_paths.h"

using namespace quadsim;
using test::QuadsimProcess;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitVideoFailed = 5;
constexpr int kExitOutputFailed = 6;
constexpr int kExitSignalBase = 128;
// A 64 KiB disk holds the resolved config and a few dozen log rows of a stand run.
constexpr const char* kSmallDisk = "size=64k";
// Long enough that no test's run ends by itself before it is signalled (the stand runs ~20x real time).
constexpr const char* kLongRun_s = "300";
// Log bytes that show the loop is stepping (the header alone is about 2 KiB).
constexpr std::uintmax_t kRunningLogBytes = 8 * 1024;
// From a signal to the exit: the next step, the summary; generous for a loaded CI machine.
constexpr double kStopLatency_s = 5.0;
// configs/stand.yaml logs at 100 Hz: the last row is at most one period before the stop.
constexpr double kStandLogPeriod_s = 0.01;
// Slack on times read back from the 12-digit log.
constexpr double kLogTimeTolerance_s = 1e-9;
// Longest any test waits for a run to get going (build machines are shared).
constexpr double kStartTimeout_s = 60.0;

const std::string kStand = test::source_dir().string() + "/configs/stand.yaml";

// A scratch directory for a test that mounts a disk at <it>/disk; a mount a
// crashed earlier run left there is detached first, so the directory can be cleared.
std::filesystem::path disk_scratch_dir(const std::string& name) {
  const auto disk = std::filesystem::path(QUADSIM_BINARY_DIR) / "test_scratch" / name / "disk";
  ::umount2(disk.c_str(), MNT_DETACH);
  return test::scratch_dir(name);
}

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

std::uintmax_t size_or_zero(const std::filesystem::path& p) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(p, ec);
  return ec ? 0 : n;
}

// Waits until the run's log shows it stepping.
bool wait_running(const std::filesystem::path& out) {
  return test::wait_until([&] { return size_or_zero(out / "log.csv") > kRunningLogBytes; }, kStartTimeout_s);
}

double last_log_time_s(const std::string& csv) {
  const auto end = csv.find_last_of('\n', csv.size() - 2);
  return std::stod(csv.substr(end + 1));
}

// Files a run left behind that a reader should never see.
std::vector<std::string> temporaries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".tmp") names.push_back(e.path().filename().string());
  return names;
}

}  // namespace

TEST_CASE("a full disk stops the run at once with exit 6, one message, whole log rows and no lost summary",
          "[reliability][disk-full]") {
  const auto root = disk_scratch_dir("reliability_disk_full");
  test::SmallDisk disk(root / "disk", kSmallDisk);
  REQUIRE(disk.mounted());
  const auto out = root / "disk" / "out";
  std::filesystem::create_directories(out);
  const std::string previous = "{\"previous\": true}\n";
  test::write_text(out / "summary.json", previous);

  QuadsimProcess run({"run", kStand, "--out", out.string(), "--quiet", "--duration", kLongRun_s}, root);
  REQUIRE(run.started());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = run.wait();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("stderr: " << run.err());
  CHECK(exit_code(status) == kExitOutputFailed);
  // At once: the disk is full after well under a simulated second, not after the 300 s run.
  CHECK(wall_s < kStopLatency_s);
  CHECK(test::line_count(run.err()) == 1);
  CHECK_THAT(run.err(), Catch::Contains("log.csv") && Catch::Contains("No space left on device"));
  CHECK(test::csv_rows_whole(test::read_text(out / "log.csv")));
  // The previous summary is neither deleted nor emptied; no temporary is left.
  CHECK(test::read_text(out / "summary.json") == previous);
  CHECK(temporaries(out).empty());
}

TEST_CASE("what a run prints on a full stdout is a failed write: exit 6", "[reliability][disk-full]") {
  const auto root = test::scratch_dir("reliability_dev_full");
  QuadsimProcess run({"run", kStand, "--out", (root / "out").string(), "--quiet", "--duration", "0.05"}, root, "/dev/full");
  REQUIRE(run.started());
  const int status = run.wait();
  const std::string err = run.err();
  INFO("stderr: " << err);
  CHECK(exit_code(status) == kExitOutputFailed);
  CHECK(test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains("stdout") && Catch::Contains("No space left on device"));
  CHECK(std::filesystem::exists(root / "out" / "summary.json"));  // the out directory's copy is whole
}

TEST_CASE("an atomic write to a full disk leaves the old file whole and no temporary", "[reliability][disk-full]") {
  const auto root = disk_scratch_dir("reliability_atomic");
  test::SmallDisk disk(root / "disk", kSmallDisk);
  REQUIRE(disk.mounted());
  const auto dir = root / "disk";
  const std::string old_text = "old summary\n";
  app::write_file_atomically(dir / "summary.json", old_text);
  CHECK(test::read_text(dir / "summary.json") == old_text);
  test::fill_disk(dir);
  CHECK_THROWS_AS(app::write_file_atomically(dir / "summary.json", std::string(16 * 1024, 's')), app::OutputError);
  CHECK(test::read_text(dir / "summary.json") == old_text);
  CHECK(temporaries(dir).empty());
  for (const auto& e : std::filesystem::directory_iterator(dir))
    CHECK(e.path().filename().string().find("summary.json.") == std::string::npos);
}

TEST_CASE("an appended file ends with its last whole piece when the disk fills", "[reliability][disk-full]") {
  const auto root = disk_scratch_dir("reliability_append");
  test::SmallDisk disk(root / "disk", kSmallDisk);
  REQUIRE(disk.mounted());
  const auto file = root / "disk" / "log.csv";
  // 1000 bytes does not divide the disk's pages, so the failing piece is cut mid-way.
  const std::string piece = std::string(999, 'r') + "\n";
  std::uintmax_t whole = 0;
  {
    app::AppendFile log(file);
    CHECK_THROWS_AS(
        [&] {
          for (;;) {
            log.append(piece);
            whole += piece.size();
          }
        }(),
        app::OutputError);
  }
  CHECK(whole > 0);
  CHECK(std::filesystem::file_size(file) == whole);
}

TEST_CASE("SIGINT, SIGTERM and SIGHUP stop the run at the next step with a summary; exit 128 + signal",
          "[reliability][signals]") {
  for (const auto& [signal, name] : std::vector<std::pair<int, std::string>>{
           {SIGINT, "SIGINT"}, {SIGTERM, "SIGTERM"}, {SIGHUP, "SIGHUP"}}) {
    INFO("signal " << name);
    const auto root = test::scratch_dir("reliability_signal_" + name);
    const auto out = root / "out";
    std::filesystem::create_directories(out);
    const std::string previous = "{\"previous\": true}\n";
    test::write_text(out / "summary.json", previous);
    QuadsimProcess run({"run", kStand, "--out", out.string(), "--quiet", "--duration", kLongRun_s}, root);
    REQUIRE(run.started());
    REQUIRE(wait_running(out));
    // A previous summary is not deleted when a run starts; it is replaced at the end.
    CHECK(test::read_text(out / "summary.json") == previous);
    REQUIRE(::kill(run.pid(), signal) == 0);
    const auto t0 = std::chrono::steady_clock::now();
    const int status = run.wait();
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < kStopLatency_s);
    INFO("stderr: " << run.err());
    CHECK(exit_code(status) == kExitSignalBase + signal);
    CHECK_THAT(run.err(), Catch::Contains("interrupted by " + name));
    const auto summary = nlohmann::json::parse(test::read_text(out / "summary.json"));
    CHECK(summary["interrupted"] == true);
    CHECK(summary["signal"] == name);
    const double stopped_at_s = summary["interrupted_at_s"].get<double>();
    CHECK(stopped_at_s > 0.0);
    CHECK(stopped_at_s < std::stod(kLongRun_s));
    CHECK(summary["sim_time_s"].get<double>() == stopped_at_s);
    const std::string log = test::read_text(out / "log.csv");
    CHECK(test::csv_rows_whole(log));
    CHECK(last_log_time_s(log) <= stopped_at_s + kLogTimeTolerance_s);
    CHECK(last_log_time_s(log) > stopped_at_s - kStandLogPeriod_s - kLogTimeTolerance_s);
  }
}

namespace {
// True once the process has exited (a zombie not yet reaped), without reaping it.
bool exited(pid_t pid) {
  const std::string stat = test::read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  return close == std::string::npos || close + 2 >= stat.size() || stat[close + 2] == 'Z';
}
}  // namespace

TEST_CASE("a signal that arrives after summary.json is written leaves the run's own exit code, as the summary says",
          "[reliability][signals]") {
  // The run's test hook (app/run/run_common.cc): once summary.json is written it says so on the FIFO and
  // waits until the test, having sent SIGINT, opens the FIFO for writing. No sleep decides the moment.
  const auto root = test::scratch_dir("reliability_signal_after_summary");
  const auto out = root / "out";
  const auto fifo = root / "after_summary.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  QuadsimProcess run({"run", kStand, "--out", out.string(), "--quiet", "--duration", "0.5"}, root, {},
                     {"QUADSIM_TEST_AFTER_SUMMARY_FIFO=" + fifo.string()});
  REQUIRE(run.started());
  // Non-blocking opens and polls: a quadsim that exits without the hook fails the test, never hangs it.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  REQUIRE(reader >= 0);
  std::string said;
  const bool heard = test::wait_until([&] {
    char buf[64];
    const ssize_t n = ::read(reader, buf, sizeof buf);
    if (n > 0) said.append(buf, static_cast<std::size_t>(n));
    return said.find('\n') != std::string::npos || exited(run.pid());
  }, kStartTimeout_s);
  ::close(reader);
  INFO("stderr: " << run.err());
  REQUIRE(heard);
  REQUIRE(said == "summary.json written\n");
  const auto summary = nlohmann::json::parse(test::read_text(out / "summary.json"));
  REQUIRE(summary["interrupted"] == false);  // written before the signal
  REQUIRE(::kill(run.pid(), SIGINT) == 0);
  int writer = -1;
  REQUIRE(test::wait_until([&] {
    writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);  // ENXIO until quadsim opens it to read
    return writer >= 0 || exited(run.pid());
  }, kStartTimeout_s));
  if (writer >= 0) ::close(writer);
  const int status = run.wait();
  INFO("stderr: " << run.err());
  // The record and the exit code agree: the run finished (exit 0) and its summary says it was not interrupted.
  CHECK(exit_code(status) == 0);
  CHECK(nlohmann::json::parse(test::read_text(out / "summary.json")) == summary);
  CHECK(run.err().find("interrupted") == std::string::npos);
}

TEST_CASE("a run interrupted while recording finalises its video", "[reliability][signals][video]") {
  if (::access("/usr/bin/ffmpeg", X_OK) != 0 || ::access("/usr/bin/ffprobe", X_OK) != 0) {
    WARN("skipped: no /usr/bin/ffmpeg and ffprobe");
    return;
  }
  const auto root = test::scratch_dir("reliability_signal_video");
  const auto out = root / "out";
  QuadsimProcess run({"run", kStand, "--out", out.string(), "--quiet", "--duration", kLongRun_s, "--video",
                      (out / "v.mp4").string(), "--set", "video.shadows=false"},
                     root);
  REQUIRE(run.started());
  // A few frames in (one every 1/30 s of simulation, 33 log rows apart).
  REQUIRE(test::wait_until([&] { return size_or_zero(out / "v.mp4") > 0 || size_or_zero(out / "log.csv") > 4 * kRunningLogBytes; },
                           kStartTimeout_s));
  REQUIRE(::kill(run.pid(), SIGINT) == 0);
  const int status = run.wait();
  INFO("stderr: " << run.err());
  CHECK(exit_code(status) == kExitSignalBase + SIGINT);
  const auto summary = nlohmann::json::parse(test::read_text(out / "summary.json"));
  CHECK(summary["interrupted"] == true);
  CHECK(summary["video"]["error"].is_null());
  CHECK(summary["video"]["frames"].get<long>() > 0);
  // ffprobe reads the whole container: a stream cut off without its moov atom fails here.
  const app::ChildResult probe =
      app::run_child({"/usr/bin/ffprobe", "-v", "error", "-i", (out / "v.mp4").string()}, kStartTimeout_s);
  CHECK(probe.started);
  CHECK(WIFEXITED(probe.status));
  CHECK(WEXITSTATUS(probe.status) == 0);
}

TEST_CASE("a second run into a busy out directory fails at once, naming the holder's pid", "[reliability][lock]") {
  const auto root = test::scratch_dir("reliability_lock");
  const auto out = root / "out";
  const auto second_capture = root / "second";
  std::filesystem::create_directories(second_capture);
  QuadsimProcess first({"run", kStand, "--out", out.string(), "--quiet", "--duration", kLongRun_s}, root);
  REQUIRE(first.started());
  REQUIRE(wait_running(out));
  const std::uintmax_t log_before = size_or_zero(out / "log.csv");
  QuadsimProcess second({"run", kStand, "--out", out.string(), "--quiet", "--duration", "0.1"}, second_capture);
  REQUIRE(second.started());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = second.wait();
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < kStopLatency_s);
  INFO("second stderr: " << second.err());
  CHECK(exit_code(status) == kExitBadInput);
  CHECK_THAT(second.err(), Catch::Contains("pid " + std::to_string(first.pid())) && Catch::Contains("--out"));
  CHECK(test::line_count(second.err()) == 1);
  // The first run's log went on growing: the second did not truncate it.
  CHECK(size_or_zero(out / "log.csv") >= log_before);
  REQUIRE(::kill(first.pid(), SIGINT) == 0);
  CHECK(exit_code(first.wait()) == kExitSignalBase + SIGINT);
  CHECK(test::csv_rows_whole(test::read_text(out / "log.csv")));
  // Once the holder is gone, the directory is free again.
  QuadsimProcess third({"run", kStand, "--out", out.string(), "--quiet", "--duration", "0.1"}, second_capture);
  CHECK(exit_code(third.wait()) == 0);
}

TEST_CASE("a symbolic link planted in the out directory is an error and its target is untouched", "[reliability][symlink]") {
  for (const std::string name : {"log.csv", "summary.json", ".summary.json.tmp", "summary.json.tmp", "config.resolved.yaml"}) {
    INFO("planted " << name);
    const auto root = test::scratch_dir("reliability_symlink");
    const auto out = root / "out";
    std::filesystem::create_directories(out);
    const auto target = root / "precious.txt";
    test::write_text(target, "precious\n");
    std::filesystem::create_symlink(target, out / name);
    QuadsimProcess run({"run", kStand, "--out", out.string(), "--quiet", "--duration", "0.1"}, root);
    const int status = run.wait();
    INFO("stderr: " << run.err());
    CHECK(exit_code(status) == kExitBadInput);
    CHECK_THAT(run.err(), Catch::Contains("symbolic link") && Catch::Contains(name));
    CHECK(test::read_text(target) == "precious\n");
  }
}

TEST_CASE("output files are never written through a link", "[reliability][symlink]") {
  const auto root = test::scratch_dir("reliability_nofollow");
  const auto target = root / "precious.txt";
  test::write_text(target, "precious\n");
  std::filesystem::create_symlink(target, root / "log.csv");
  std::filesystem::create_symlink(target, root / "summary.json");
  std::filesystem::create_symlink(target, root / "frame.png");
  CHECK_THROWS_AS(app::AppendFile(root / "log.csv"), app::OutputError);
  CHECK_THROWS_AS(app::write_file_atomically(root / "summary.json", "x"), app::OutputError);
  CHECK_THROWS_AS(app::write_file(root / "frame.png", "x"), app::OutputError);
  CHECK(test::read_text(target) == "precious\n");
}

TEST_CASE("a PNG is never written through a planted link: write_png and render-figures' strip", "[reliability][symlink]") {
  const auto root = test::scratch_dir("reliability_png_link");
  const auto target = root / "precious.txt";
  test::write_text(target, "precious\n");
  std::filesystem::create_symlink(target, root / "plot.png");
  CHECK_THROWS_AS(render::write_png(root / "plot.png", render::Image(4, 4)), app::OutputError);
  CHECK(test::read_text(target) == "precious\n");
  // Through the CLI: the strip goes outside any locked out directory, so only the write itself can refuse the link.
  std::filesystem::create_symlink(target, root / "strip.png");
  QuadsimProcess run({"render-figures", kStand, "--times", "0", "--strip", (root / "strip.png").string()}, root);
  const int status = run.wait();
  INFO("stderr: " << run.err());
  CHECK(exit_code(status) == kExitOutputFailed);
  CHECK_THAT(run.err(), Catch::Contains("strip.png"));
  CHECK(test::read_text(target) == "precious\n");
  CHECK(std::filesystem::is_symlink(root / "strip.png"));
}

TEST_CASE("a scenario with nothing to record: --video or --frames is exit 2, one line, nothing written",
          "[reliability][video]") {
  const std::string swing = test::source_dir().string() + "/configs/swing_leg.yaml";
  const auto root = test::scratch_dir("reliability_swing_video");
  const auto out = root / "out";
  for (const std::vector<std::string>& option : {std::vector<std::string>{"--video", (root / "v.mp4").string()},
                                                 std::vector<std::string>{"--frames", (root / "frames").string()}}) {
    for (const char* command : {"run", "validate"}) {
      INFO(command << " " << option[0]);
      std::vector<std::string> args = {command, swing, "--out", out.string(), "--duration", "0.1"};
      args.insert(args.end(), option.begin(), option.end());
      QuadsimProcess run(args, root);
      const int status = run.wait();
      INFO("stderr: " << run.err());
      CHECK(exit_code(status) == kExitBadInput);
      CHECK(test::line_count(run.err()) == 1);
      CHECK_THAT(run.err(), Catch::Contains(option[0]) && Catch::Contains("swing_leg") && Catch::Contains("records no video"));
      CHECK_FALSE(std::filesystem::exists(out));
      CHECK_FALSE(std::filesystem::exists(root / "v.mp4"));
      CHECK_FALSE(std::filesystem::exists(root / "frames"));
    }
  }
  // The config's own video keys (here through --set) are refused the same way, naming the key.
  QuadsimProcess run({"run", swing, "--out", out.string(), "--set", "video.enabled=true"}, root);
  const int status = run.wait();
  INFO("stderr: " << run.err());
  CHECK(exit_code(status) == kExitBadInput);
  CHECK_THAT(run.err(), Catch::Contains("video.enabled") && Catch::Contains("records no video"));
  CHECK_FALSE(std::filesystem::exists(out));
  // render-figures has no frames to draw either.
  QuadsimProcess figures({"render-figures", swing, "--times", "0", "--out", out.string()}, root);
  CHECK(exit_code(figures.wait()) == kExitBadInput);
  CHECK_THAT(figures.err(), Catch::Contains("records no video"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("config.resolved.yaml stores output paths relative to the out directory", "[reliability][paths]") {
  const auto root = test::scratch_dir("reliability_paths");
  const auto out = root / "out";
  const auto elsewhere = root / "elsewhere";
  std::filesystem::create_directories(elsewhere);
  struct Case {
    std::vector<std::string> args;
    std::string file_line, frames_line;
  };
  const std::vector<Case> cases = {
      // Inside the out directory: relative to it.
      {{"--video", (out / "clips" / "v.mp4").string(), "--frames", (out / "frames").string()}, "file: \"clips/v.mp4\"",
       "frames_dir: \"frames\""},
      // Elsewhere, named on the command line: only the name, so a re-run writes into its own out directory.
      {{"--video", (elsewhere / "v.mp4").string(), "--frames", (elsewhere / "frames").string()}, "file: \"v.mp4\"",
       "frames_dir: \"frames\""},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"run",     kStand, "--out", out.string(), "--quiet", "--duration", "0.05",
                                     "--set",   "video.ffmpeg=/nonexistent/ffmpeg"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    QuadsimProcess run(args, root);
    INFO("stderr: " << run.err());
    CHECK(exit_code(run.wait()) == kExitVideoFailed);  // no ffmpeg: the paths are what is checked
    const std::string resolved = test::read_text(out / "config.resolved.yaml");
    INFO(resolved);
    CHECK_THAT(resolved, Catch::Contains(c.file_line) && Catch::Contains(c.frames_line));
    CHECK(resolved.find(root.string()) == std::string::npos);
  }
  // A config's own relative output path may not leave the out directory.
  test::write_text(root / "escape.yaml", "robot: " + test::source_dir().string() +
                                             "/robots/laikago/laikago.yaml\nduration_s: 0.05\nvideo: {frames_dir: ../escaped}\n");
  QuadsimProcess escape({"run", (root / "escape.yaml").string(), "--out", (root / "out2").string(), "--quiet"}, root);
  INFO("stderr: " << escape.err());
  CHECK(exit_code(escape.wait()) == kExitBadInput);
  CHECK_THAT(escape.err(), Catch::Contains("video.frames_dir") && Catch::Contains("../escaped"));
  CHECK_FALSE(std::filesystem::exists(root / "escaped"));
}

TEST_CASE("an ffmpeg that never reads its input is killed and reported; the run goes on", "[reliability][child]") {
  const auto root = test::scratch_dir("reliability_stuck_ffmpeg");
  const auto out = root / "out";
  const auto fake = root / "stuck-ffmpeg";
  const auto pid_file = root / "ffmpeg.pid";
  test::write_text(fake, "#!/bin/sh\necho $$ > '" + pid_file.string() + "'\nexec sleep 3600\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  QuadsimProcess run({"run", kStand, "--out", out.string(), "--quiet", "--duration", "0.2", "--video",
                      (out / "v.mp4").string(), "--set", "video.ffmpeg=" + fake.string(), "--set", "video.shadows=false"},
                     root);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = run.wait();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("stderr: " << run.err());
  CHECK(exit_code(status) == kExitVideoFailed);
  CHECK(wall_s < render::kFrameDeadline_s + kStartTimeout_s);
  CHECK_THAT(run.err(), Catch::Contains("took no input") && Catch::Contains("killed"));
  CHECK(std::filesystem::exists(out / "summary.json"));
  const pid_t ffmpeg_pid = std::stoi(test::read_text(pid_file));
  CHECK(::kill(ffmpeg_pid, 0) != 0);  // gone, not left sleeping
}

TEST_CASE("a child past its deadline is killed with its process group", "[reliability][child]") {
  // Short enough to keep the test quick, long enough for /bin/sh to start.
  constexpr double kDeadline_s = 0.3;
  constexpr double kKillSlack_s = 5.0;
  const auto t0 = std::chrono::steady_clock::now();
  const app::ChildResult r = app::run_child({"/bin/sh", "-c", "sleep 100 & sleep 100"}, kDeadline_s);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.started);
  CHECK(r.timed_out);
  CHECK(wall_s >= kDeadline_s);
  CHECK(wall_s < kDeadline_s + kKillSlack_s);
  const app::ChildResult missing = app::run_child({"/nonexistent/program"}, kDeadline_s);
  CHECK_FALSE(missing.started);
  CHECK_THAT(missing.error, Catch::Contains("/nonexistent/program"));
}

TEST_CASE("an unusable out directory exits 2 with a message", "[reliability][out-dir]") {
  const auto root = disk_scratch_dir("reliability_unusable");
  test::write_text(root / "a_file", "x");
  test::SmallDisk disk(root / "disk", kSmallDisk);
  REQUIRE(disk.mounted());
  REQUIRE(disk.make_read_only());
  for (const auto& [out, why] : std::vector<std::pair<std::filesystem::path, std::string>>{
           {root / "a_file", "not a directory"}, {root / "a_file" / "under", "not a directory"}, {root / "disk" / "out", "Read-only"}}) {
    INFO("--out " << out);
    QuadsimProcess run({"run", kStand, "--out", out.string(), "--quiet", "--duration", "0.05"}, root);
    const int status = run.wait();
    INFO("stderr: " << run.err());
    CHECK(exit_code(status) == kExitBadInput);
    CHECK(test::line_count(run.err()) == 1);
    CHECK_THAT(run.err(), Catch::StartsWith("quadsim: error: command line: --out: ") && Catch::Contains(why));
  }
  // The same checks when a run is started in-process (not only through main's).
  app::RunConfig config;
  app::RunOptions options;
  options.out_dir = root / "a_file";
  CHECK_THROWS_AS([&] { const app::OutDirLock lock = app::prepare_out_dir(config, options); }(), InputError);
  options.out_dir = root / "disk" / "out";
  CHECK_THROWS_AS([&] { const app::OutDirLock lock = app::prepare_out_dir(config, options); }(), InputError);
}
