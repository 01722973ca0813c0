// quadsim's exit codes with their meanings: what `quadsim schema cli` prints
// (docs/reference/cli.md). app/cli/cli.cc's constants are read from this
// table by name; docs/guides/running.md's table and
// tests/app/cli_parity_test.cc produce each code from a real case.
#pragma once

#include <string_view>

namespace quadsim::app {

struct ExitCode {
  int code;
  std::string_view name;
  std::string_view meaning;
};

// A run stopped by a signal exits as a shell reports one: this plus the signal's number.
inline constexpr int kSignalExitBase = 128;

inline constexpr ExitCode kExitCodes[] = {
    {0, "ok", "ok (also `--help` and `--version`); a sweep that ran, whatever its points did"},
    {2, "bad_input", "bad input, command line included: one line on stderr naming file, key, value and what was expected; nothing written"},
    {3, "diverged", "the simulation diverged (`summary.json` says when and where)"},
    {4, "fell", "the robot fell (base height or tilt left the bounds of `evaluation`)"},
    {5, "video_failed", "the video failed (ffmpeg missing or failing); the other outputs are written"},
    {6, "output_failed", "an output could not be written (disk full, I/O error): the run stopped at once; the log ends with a whole row"},
    {7, "slurm_failed", "`sweep --backend slurm`: sbatch or squeue failed (not installed, no controller, a bad partition)"},
    {70, "internal", "internal error: a bug in quadsim, please report it"},
    {kSignalExitBase, "signal",
     "128 + the signal's number: stopped by SIGHUP (129), SIGINT (130) or SIGTERM (143) at the next step; "
     "outputs written, `summary.json` says `\"interrupted\": true`"},
};

// The code of a name in kExitCodes (-1 for none).
constexpr int exit_code(std::string_view name) {
  for (const ExitCode& e : kExitCodes)
    if (e.name == name) return e.code;
  return -1;
}

}  // namespace quadsim::app
