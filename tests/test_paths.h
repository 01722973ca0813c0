// Where tests find the project's files and the shared reference models.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

namespace quadsim::test {

inline std::filesystem::path source_dir() { return QUADSIM_SOURCE_DIR; }
inline std::filesystem::path shared_dir() { return QUADSIM_SHARED_DIR; }

// ctest reports exit code 77 as "skipped" (SKIP_RETURN_CODE, tests/CMakeLists.txt).
inline constexpr int kSkipExitCode = 77;

// Skips the running test case when ../shared is absent.
inline std::filesystem::path require_shared(const std::filesystem::path& relative) {
  const std::filesystem::path p = shared_dir() / relative;
  if (!std::filesystem::exists(p)) {
    std::cout << "skipped: " << p << " is absent (../shared is not beside the project)\n";
    std::exit(kSkipExitCode);
  }
  return p;
}

// A fresh, empty directory under the build tree for one test's files.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(QUADSIM_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace quadsim::test
