// The fuzz harnesses: one per input reader, as plain functions, so the
// libFuzzer executables (fuzz_main.cc, QUADSIM_FUZZ=ON) and the regression
// replay test (regressions_test.cc, every build) run the same code.
//
// Contract of each harness: it takes one input of any bytes and returns 0.
// Rejecting the input with an InputError is a correct outcome. Anything else
// is a bug the fuzzer reports: another exception escaping (quadsim would exit
// 70 "internal error"), a failed consistency check (abort with a message), a
// sanitizer report, a crash or a hang.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace quadsim::fuzz {

// Scenario YAML (app::load_run_config) with a round-trip check: an accepted
// config's resolved YAML (config::to_yaml, as config.resolved.yaml) must load
// again and resolve to the same text. Lines after kSetSeparator are --set
// overrides.
int scenario(const std::uint8_t* data, std::size_t size);
inline constexpr std::string_view kSetSeparator = "\n#@@SET@@\n";

// Robot YAML, then after kUrdfSeparator its URDF (written beside it as
// robot.urdf): load_robot, load_urdf, the world built and stepped kSteps.
int robot(const std::uint8_t* data, std::size_t size);
inline constexpr std::string_view kUrdfSeparator = "\n#@@URDF@@\n";

// Gait YAML (app::load_gait); an accepted gait must pass the scheduler's
// validate() and schedule every leg over a few cycles with finite times.
int gait(const std::uint8_t* data, std::size_t size);

// A sweep success criterion (app::Criterion): parsed, then evaluated against a
// lookup that gives each key a fixed value chosen by its first letter (number,
// bool, string, NaN, or missing), so type and missing-key errors are reached.
// Checks: text() is the input, every identifier occurs in it, a second parse
// and evaluation agree, and every error message starts "column N: ".
int criterion(const std::uint8_t* data, std::size_t size);

// A robot harness input from a shipped robot YAML and the URDF it names.
std::string robot_input(const std::filesystem::path& robot_yaml);

}  // namespace quadsim::fuzz
