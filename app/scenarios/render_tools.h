// Rendering commands of the app: frame strips (thesis figures) and the
// rendering benchmark. The renderer itself is in app/render/.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/render/image.h"
#include "app/render/renderer.h"
#include "app/outputs/summary.h"

#include "app/run/run.h"

namespace quadsim::app {

// Runs a scenario (to the last time, at most its duration) with snapshots at
// times_s into options.out_dir, then writes them side by side to strip_file.
// The config's own video and frames are off for this run. Throws InputError
// for a time outside [0, duration_s].
void render_strip(RunConfig config, const RunOptions& options, const std::vector<double>& times_s,
                  const std::filesystem::path& strip_file);

// A side view made into a figure: view (rendered by camera, which must look
// along +y with z up) on white with a frame, x and z axes in cm with ticks,
// labels and light grid lines, axis titles and title, text in the video
// overlay's font (render::Font). The scale is exact on the plane y = y_plane_m
// (the plane the figure is about, e.g. a foot path's); nearer or farther parts
// are drawn larger or smaller by the perspective. Throws std::invalid_argument
// when the camera does not look along +y, InputError when no font is found.
render::Image with_xz_axes_cm(const render::Image& view, const render::Camera& camera, double y_plane_m,
                              const std::string& title);

// `quadsim bench render`: median frame time of the project Laikago at
// 640x480 and 1280x720, and the real-time factor of a run with video.
Summary bench_render();

}  // namespace quadsim::app
