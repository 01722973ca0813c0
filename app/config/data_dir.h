// Where quadsim's data is at run time: the robots, configs and plot scripts a
// run needs, laid out as an installed share/quadsim (robots/, configs/,
// scripts/). Nothing is compiled in, so an installed quadsim never points back
// at its source tree.
#pragma once

#include <filesystem>
#include <stdexcept>

namespace quadsim::app {

// The environment variable that names the data directory, overriding the search.
inline constexpr const char* kDataDirVariable = "QUADSIM_DATA_DIR";

class DataDirError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// $QUADSIM_DATA_DIR when set; else the first share/quadsim with a robots/ in it
// beside the file that holds this code (libquadsim.so, the quadsim executable
// or the Python module) or one of that file's parent directories: an install
// prefix's P/share/quadsim, or the build tree's build/share/quadsim, which the
// build makes with links to the source's robots, configs and scripts.
// Throws DataDirError (one line: where it looked, what to set) when neither is usable.
std::filesystem::path data_dir();

// The PyBullet Laikago (tests/data/laikago_pybullet.yaml, its meshes in
// ../shared) that the benches compare against: a build tree's
// share/quadsim/reference links to the source's tests/data; an install has
// none. Empty when it or ../shared's meshes are absent.
std::filesystem::path pybullet_reference();

}  // namespace quadsim::app
