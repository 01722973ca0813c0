// Video export: frame count and duration (ffprobe), unsafe characters in the
// output path, a missing or failing ffmpeg. Programs run via posix_spawn, never a shell.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/render/video_writer.h"
#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "test_paths.h"

extern char** environ;

using namespace quadsim;

namespace {

constexpr int kFps = 30;
constexpr double kRunDuration_s = 1.0;
// ffprobe reports the container duration to the millisecond; a frame is 33 ms.
constexpr double kDurationTolerance_s = 0.5 / kFps;

struct Output {
  int status = -1;
  std::string out;
  std::string err;
};

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs argv[0] (looked up in PATH) with cwd as working directory; collects stdout and stderr.
Output run_program(std::vector<std::string> args, const std::filesystem::path& cwd) {
  const auto out_file = cwd / ".stdout", err_file = cwd / ".stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  Output o;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return o;
  int status = 0;
  waitpid(pid, &status, 0);
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read(out_file);
  o.err = read(err_file);
  std::filesystem::remove(out_file);
  std::filesystem::remove(err_file);
  return o;
}

struct Probe {
  long frames = -1;
  double duration_s = -1.0;
  int width = 0, height = 0;
  std::string codec, pix_fmt;
};

Probe ffprobe(const std::filesystem::path& video) {
  const Output o = run_program({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                "stream=nb_read_frames,width,height,codec_name,pix_fmt:format=duration", "-of", "json",
                                video.string()},
                               video.parent_path());
  INFO(o.err);
  REQUIRE(o.status == 0);
  const auto j = nlohmann::json::parse(o.out);
  Probe p;
  const auto& s = j["streams"][0];
  p.frames = std::stol(s["nb_read_frames"].get<std::string>());
  p.width = s["width"];
  p.height = s["height"];
  p.codec = s["codec_name"];
  p.pix_fmt = s["pix_fmt"];
  p.duration_s = std::stod(j["format"]["duration"].get<std::string>());
  return p;
}

app::RunResult run_stand(const std::filesystem::path& out, std::vector<std::string> overrides) {
  setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/stand.yaml";
  o.out_dir = out;
  o.progress = false;
  overrides.push_back("duration_s=" + std::to_string(kRunDuration_s));
  overrides.push_back("video.width=320");
  overrides.push_back("video.height=240");
  return app::run_scenario(app::load_run_config(o.config_path, overrides), o);
}

}  // namespace

TEST_CASE("a run's MP4 has fps * duration frames and the run's duration", "[video]") {
  const auto dir = test::scratch_dir("video_frames");
  const auto r = run_stand(dir, {"video.enabled=true", "video.frames_dir=frames", "video.snapshot_times_s=[0.5]"});
  REQUIRE_FALSE(r.video_failed);
  const Probe p = ffprobe(dir / "video.mp4");
  CHECK(p.frames == std::lround(kFps * kRunDuration_s));
  CHECK(p.duration_s == Approx(kRunDuration_s).margin(kDurationTolerance_s));
  CHECK(p.codec == "h264");
  CHECK(p.pix_fmt == "yuv420p");
  CHECK(p.width == 320);
  CHECK(p.height == 240);
  CHECK(r.summary["video"]["frames"] == std::lround(kFps * kRunDuration_s));
  long pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "frames")) pngs += e.path().extension() == ".png";
  CHECK(pngs == std::lround(kFps * kRunDuration_s));
  CHECK(std::filesystem::exists(dir / "snapshot_0.500s.png"));
}

TEST_CASE("an output path with spaces and shell metacharacters is just a path", "[video][cli]") {
  const auto dir = test::scratch_dir("video_unsafe_path");
  const std::string name = "a b;$(touch x)'\"`touch y`&.mp4";
  const Output o = run_program({QUADSIM_EXE, "run", (test::source_dir() / "configs/stand.yaml").string(), "--quiet",
                                "--duration", "0.5", "--out", (dir / "out $(touch z)").string(), "--set",
                                "video.width=160", "--set", "video.height=120", "--video", name, "--frames",
                                "frames; touch w"},
                               dir);
  INFO(o.err);
  REQUIRE(o.status == 0);
  CHECK(std::filesystem::is_regular_file(dir / name));
  CHECK(ffprobe(dir / name).frames == 15);
  CHECK(std::filesystem::is_directory(dir / "frames; touch w"));
  for (const char* stray : {"x", "y", "z", "w"}) {
    CHECK_FALSE(std::filesystem::exists(dir / stray));
    CHECK_FALSE(std::filesystem::exists(test::source_dir() / stray));
  }
}

TEST_CASE("a missing ffmpeg gives a clear error and keeps the run's other outputs", "[video]") {
  const auto dir = test::scratch_dir("video_no_ffmpeg");
  SECTION("a configured ffmpeg path that does not exist") {
    const auto r = run_stand(dir, {"video.enabled=true", "video.ffmpeg=/nonexistent/ffmpeg", "video.snapshot_times_s=[0.2]"});
    CHECK(r.video_failed);
    const std::string error = r.summary["video"]["error"];
    CHECK_THAT(error, Catch::Contains("cannot start ffmpeg '/nonexistent/ffmpeg'") &&
                          Catch::Contains("No such file or directory"));
    CHECK(r.summary["video"]["file"].is_null());
    CHECK(std::filesystem::exists(dir / "snapshot_0.200s.png"));
  }
  SECTION("a PATH without ffmpeg") {
    const std::string path = std::getenv("PATH");
    setenv("PATH", "/nonexistent", 1);
    const auto r = run_stand(dir, {"video.enabled=true"});
    setenv("PATH", path.c_str(), 1);
    CHECK(r.video_failed);
    CHECK_THAT(r.summary["video"]["error"].get<std::string>(), Catch::Contains("install ffmpeg"));
  }
  SECTION("an ffmpeg that fails at once (broken pipe, exit status)") {
    const auto r = run_stand(dir, {"video.enabled=true", "video.ffmpeg=false"});
    CHECK(r.video_failed);
    CHECK_THAT(r.summary["video"]["error"].get<std::string>(), Catch::Contains("ffmpeg 'false'"));
  }
  // Whatever failed, the run finished and wrote everything else.
  CHECK(std::filesystem::exists(dir / "summary.json"));
  CHECK(std::filesystem::exists(dir / "log.csv"));
  CHECK(std::filesystem::exists(dir / "config.resolved.yaml"));
}

TEST_CASE("the CLI exits with 5 and says why when the video fails", "[video][cli]") {
  const auto dir = test::scratch_dir("video_cli_no_ffmpeg");
  const Output o = run_program({QUADSIM_EXE, "run", (test::source_dir() / "configs/stand.yaml").string(), "--quiet",
                                "--duration", "0.2", "--out", (dir / "out").string(), "--set",
                                "video.ffmpeg=/nonexistent/ffmpeg", "--video", "v.mp4"},
                               dir);
  CHECK(o.status == 5);
  CHECK_THAT(o.err, Catch::Contains("quadsim: video: cannot start ffmpeg") && Catch::Contains("other outputs are kept"));
  CHECK(std::filesystem::exists(dir / "out/summary.json"));
  CHECK(std::filesystem::exists(dir / "out/log.csv"));
}

TEST_CASE("VideoWriter rejects odd sizes and wrong frames", "[video]") {
  const auto dir = test::scratch_dir("video_writer");
  CHECK_THROWS_AS(render::VideoWriter({dir / "odd.mp4", 321, 240, 30.0, "ffmpeg"}), render::VideoError);
  render::VideoWriter w({dir / "ok.mp4", 64, 48, 30.0, "ffmpeg"});
  CHECK_THROWS_AS(w.write(render::Image(32, 48)), render::VideoError);
  w.write(render::Image(64, 48));
  w.close();
  CHECK(w.frames_written() == 1);
  CHECK(ffprobe(dir / "ok.mp4").frames == 1);
}

TEST_CASE("a video in a place that cannot be written says so, not that ffmpeg is missing", "[video]") {
  // /proc takes no new files, even as root.
  try {
    render::VideoWriter w({"/proc/quadsim_test.mp4", 64, 48, 30.0, "ffmpeg"});
    FAIL("expected a VideoError");
  } catch (const render::VideoError& e) {
    const std::string msg = e.what();
    CHECK_THAT(msg, Catch::Contains("/proc/quadsim_test.mp4") && Catch::Contains("cannot write"));
    CHECK_THAT(msg, !Catch::Contains("install ffmpeg"));
  }
}
