// Rendering commands of the app: frame strips (thesis figures) and the
// rendering benchmark. The renderer itself is in app/render/.
#pragma once

#include <filesystem>
#include <vector>

#include "app/summary.h"

#include "app/run.h"

namespace quadsim::app {

// Runs a scenario (to the last time, at most its duration) with snapshots at
// times_s into options.out_dir, then writes them side by side to strip_file.
// The config's own video and frames are off for this run. Throws InputError
// for a time outside [0, duration_s].
void render_strip(RunConfig config, const RunOptions& options, const std::vector<double>& times_s,
                  const std::filesystem::path& strip_file);

// `quadsim bench render`: median frame time of the project Laikago at
// 640x480 and 1280x720, and the real-time factor of a run with video.
Summary bench_render();

}  // namespace quadsim::app
