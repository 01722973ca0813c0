#include "app/config/data_dir.h"

#include <cstdlib>
#include <string>
#include <system_error>

#include <dlfcn.h>
#include <link.h>

namespace quadsim::app {
namespace {

namespace fs = std::filesystem;

// Directories above the code's own file to try: bin/ or lib/ (1), build/app/ (2),
// build/tests/app/ or build/python/quadsim/ (3), lib/python3/dist-packages/quadsim/ (4).
constexpr int kSearchLevels = 4;
constexpr const char* kRelativeDataDir = "share/quadsim";

bool is_data_dir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "robots", ec);
}

// The file (shared library or executable) this function was linked into.
fs::path own_file() {
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&own_file), &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0')
    return map->l_name;
  // The main program's link map has no name: the executable itself.
  return "/proc/self/exe";
}

}  // namespace

fs::path data_dir() {
  if (const char* env = std::getenv(kDataDirVariable); env != nullptr && env[0] != '\0') {
    if (!is_data_dir(env))
      throw DataDirError(std::string(kDataDirVariable) + "=" + env +
                         ": not a quadsim data directory (expected robots/, configs/ and scripts/ in it)");
    return env;
  }
  std::error_code ec;
  const fs::path file = fs::canonical(own_file(), ec);
  if (ec) throw DataDirError("cannot find quadsim's data directory: " + own_file().string() + ": " + ec.message() +
                             "; set " + kDataDirVariable);
  fs::path dir = file.parent_path();
  for (int level = 0; level < kSearchLevels && !dir.empty(); ++level, dir = dir.parent_path()) {
    if (is_data_dir(dir / kRelativeDataDir)) return dir / kRelativeDataDir;
    if (dir == dir.root_path()) break;
  }
  throw DataDirError("cannot find quadsim's data directory: no " + std::string(kRelativeDataDir) +
                     "/robots in the " + std::to_string(kSearchLevels) + " directories above " + file.string() +
                     "; set " + kDataDirVariable + " to an installed share/quadsim");
}

fs::path pybullet_reference() {
  std::error_code ec;
  // Resolved first: the YAML's URDF path (../../../shared) is relative to the source's tests/data.
  const fs::path dir = fs::canonical(data_dir() / "reference", ec);
  if (ec) return {};
  const fs::path yaml = dir / "laikago_pybullet.yaml";
  const bool meshes = fs::exists(dir / "../../../shared/robots/laikago-pybullet/laikago_toes_zup.urdf", ec);
  return fs::exists(yaml, ec) && meshes ? yaml : fs::path();
}

}  // namespace quadsim::app
