// Desired SRB states over the horizon from a velocity command, as the
// reference controller builds them: roll 0, pitch constant (0 unless a body
// pitch is commanded), height constant, yaw and horizontal position
// integrated forward with the commanded yaw rate and heading-frame velocity,
// from the current position and from the current yaw or a given heading.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "controllers/mpc/srb_model.h"
#include "core/types.h"

namespace quadsim::mpc {

struct ReferenceOptions {
  double pitch_rad = 0.0;              // the desired Z-Y-X pitch (positive: nose down)
  // The yaw the reference starts from at x0's time (unset: x0's own yaw, which
  // leaves heading errors uncorrected).
  std::optional<double> heading_rad;
  // The horizontal velocity reference stays within this of x0's velocity (and
  // the positions follow it), so that a large error, after a push, is asked
  // back at a bounded rate.
  double max_velocity_error_mps = std::numeric_limits<double>::infinity();
};

// Returns N states for steps 1..N (t = k dt, k = 1..N). command.vx_mps and
// vy_mps are in the heading (yaw) frame, wz_rps about world z; height_m is the
// desired COM height above the world origin's z.
std::vector<Vector13> make_reference(const Vector13& x0, const Command& command, double height_m, int horizon_steps,
                                     double dt_s, const ReferenceOptions& options = {});

}  // namespace quadsim::mpc
