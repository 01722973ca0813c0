// `quadsim bench <what>`: benchmark programs that print JSON figures.
#pragma once

#include "app/outputs/summary.h"
#include "app/sweep/sweep_run.h"

namespace quadsim::app {

// Standing robot, one entry per URDF (the project's; PyBullet's when
// ../shared is present), each with all collision shapes and with feet only.
Summary bench_physics(int steps);

// The MPC alone on the problems (>= 300) the locomotion loop solves in
// configs/trot.yaml's trot on the robot of robot_yaml (no path: the Laikago),
// recorded from a run (app/scenarios/mpc_recording.h) and solved again in the
// loop's order, warm-started as there; with the sparse LDL^T and with MUMPS.
Summary bench_mpc(int problems, const std::filesystem::path& robot_yaml = {});

// A 20 s trot (configs/trot.yaml, no video, no plots): real-time factor and wall
// time per simulated second in physics, MPC, the rest of the controller (swing,
// scheduling) and logging; with the MPC on this thread and on a second one.
Summary bench_trot(double duration_s);

// A sweep of 8 five-second trot points run with 1 and with 2 local workers:
// points per minute, parallel efficiency, per-point overhead (a point's wall
// time beyond its simulation loop); and, when sbatch reaches a controller,
// Slurm's submission-to-first-task latency.
Summary bench_sweep(const PointRunner& runner);

// A long trot (configs/trot.yaml, log at 1 Hz, no plots) without video for
// duration_s, then (when video_duration_s > 0) with a 160x120 video: the
// resident set at start and end, its peak, and its growth per simulated hour.
Summary bench_soak(double duration_s, double video_duration_s);

// The file of the library whose malloc this process calls (its name only:
// "libtcmalloc_minimal.so.4" for the quadsim executable, "libc.so.6" in a
// host that keeps glibc's), which every benchmark reports beside its figures.
std::string malloc_library();

}  // namespace quadsim::app
