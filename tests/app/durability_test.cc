// What is on disk before summary.json says a run finished: its own binary,
// because it interposes fsync (the calls pass on to libc's) to see which
// files are synced, in what order.
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "quadsim/simulation.h"
#include "test_paths.h"

namespace {

namespace fs = std::filesystem;

std::mutex synced_mutex;
std::vector<std::string> synced;  // the path of every fsync'ed descriptor, in order

std::string path_of(int fd) {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/fd/" + std::to_string(fd), ec);
  return ec ? std::string() : p.string();
}

// Where in `synced` the first path ending in `tail` is, or -1.
long first_synced(const std::vector<std::string>& paths, const std::string& tail) {
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (paths[i].size() >= tail.size() && paths[i].compare(paths[i].size() - tail.size(), tail.size(), tail) == 0)
      return static_cast<long>(i);
  return -1;
}

}  // namespace

extern "C" int fsync(int fd) {
  using Fsync = int (*)(int);
  static const auto real = reinterpret_cast<Fsync>(::dlsym(RTLD_NEXT, "fsync"));
  {
    std::lock_guard<std::mutex> lock(synced_mutex);
    synced.push_back(path_of(fd));
  }
  return real(fd);
}

TEST_CASE("a run's log.csv is fsynced before its summary.json is written, in every scenario kind", "[reliability][durability]") {
  struct Case {
    const char* config;
    std::vector<std::string> set;
  };
  for (const Case& c : {Case{"trot.yaml", {"duration_s=0.3", "locomotion.plots=false"}}, Case{"stand.yaml", {"duration_s=0.3"}},
                        Case{"swing_leg.yaml", {"duration_s=0.3", "swing_leg.plots=false"}}}) {
    const std::string config = c.config;
    INFO(config);
    const fs::path out = quadsim::test::scratch_dir("durability_" + config);
    {
      std::lock_guard<std::mutex> lock(synced_mutex);
      synced.clear();
    }
    quadsim::SimulationOptions options;
    options.out = out;
    options.set = c.set;
    quadsim::Simulation sim(quadsim::test::source_dir() / "configs" / config, options);
    sim.run();
    std::vector<std::string> paths;
    {
      std::lock_guard<std::mutex> lock(synced_mutex);
      paths = synced;
    }
    REQUIRE(fs::exists(out / "summary.json"));
    const long log = first_synced(paths, "/log.csv");
    // summary.json is written to a temporary, synced, then renamed over the old one.
    long summary = -1;
    for (std::size_t i = 0; i < paths.size() && summary < 0; ++i)
      if (paths[i].find("/.summary.json.") != std::string::npos) summary = static_cast<long>(i);
    CHECK(log >= 0);
    CHECK(summary >= 0);
    CHECK(log < summary);
  }
}
