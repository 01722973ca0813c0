// Where a run finds its robots, configs and plot scripts (app/config/data_dir.h):
// nothing compiled in, so a quadsim copied away from its tree says so.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "app/config/data_dir.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using quadsim::app::data_dir;
using quadsim::app::DataDirError;

namespace {

// Sets or unsets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    if (value != nullptr) ::setenv(name, value, 1); else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, old_.c_str(), 1); else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

// A fresh directory outside the build and source trees, so no share/quadsim is above it.
fs::path temp_dir() {
  char tmpl[] = "/tmp/quadsim_data_dir_test.XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  return tmpl;
}

}  // namespace

TEST_CASE("data_dir: QUADSIM_DATA_DIR names the data directory", "[data_dir]") {
  const fs::path dir = temp_dir();
  fs::create_directory(dir / "robots");
  ScopedEnv env(quadsim::app::kDataDirVariable, dir.c_str());
  CHECK(data_dir() == dir);
  fs::remove_all(dir);
}

TEST_CASE("data_dir: a QUADSIM_DATA_DIR with no robots/ in it is refused in one line naming it", "[data_dir]") {
  const fs::path dir = temp_dir();
  ScopedEnv env(quadsim::app::kDataDirVariable, dir.c_str());
  try {
    data_dir();
    FAIL("no error for " << dir);
  } catch (const DataDirError& e) {
    const std::string message = e.what();
    CHECK(message.find("QUADSIM_DATA_DIR=" + dir.string()) != std::string::npos);
    CHECK(message.find("robots/") != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("data_dir: in the build tree it is build/share/quadsim, linked to the source's data", "[data_dir]") {
  ScopedEnv env(quadsim::app::kDataDirVariable, nullptr);
  const fs::path dir = data_dir();
  CHECK(dir == fs::path(QUADSIM_BINARY_DIR) / "share/quadsim");
  for (const char* file : {"configs/stand.yaml", "robots/laikago/laikago.urdf", "scripts/plot_locomotion.py"})
    CHECK(fs::equivalent(dir / file, quadsim::test::source_dir() / file));
}

TEST_CASE("data_dir: a quadsim with no share/quadsim near it runs and its summary says what to set", "[data_dir]") {
  // The executable copied away from the build tree: no source path compiled in can rescue it.
  const fs::path dir = temp_dir();
  fs::create_directory(dir / "bin");
  fs::copy_file(QUADSIM_EXE, dir / "bin/quadsim");
  const std::string command = "env -u QUADSIM_DATA_DIR " + (dir / "bin/quadsim").string() + " run " +
                              (quadsim::test::source_dir() / "configs/trot.yaml").string() +
                              " --duration 0.2 --out " + (dir / "out").string() + " > " + (dir / "log.txt").string() +
                              " 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream in(dir / "out/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const std::string error = summary.at("plots_error").get<std::string>();
  INFO("plots_error: " << error);
  CHECK(error.find("cannot find quadsim's data directory") != std::string::npos);
  CHECK(error.find("set QUADSIM_DATA_DIR") != std::string::npos);
  CHECK(error.find('\n') == std::string::npos);
  fs::remove_all(dir);
}
