// Desired SRB states over the horizon from a velocity command, as the
// reference controller builds them: roll 0, pitch constant (0 unless a body
// pitch is commanded), height constant, yaw and horizontal position
// integrated forward with the commanded yaw rate and heading-frame velocity,
// from the current position and from the current yaw or a given heading.
#pragma once

#include <optional>
#include <vector>

#include "controllers/mpc/srb_model.h"
#include "core/types.h"

namespace quadsim::mpc {

// Returns N states for steps 1..N (t = k dt, k = 1..N). command.vx_mps and
// vy_mps are in the heading (yaw) frame, wz_rps about world z; height_m is the
// desired COM height above the world origin's z; pitch_rad the desired Z-Y-X
// pitch (positive: nose down); heading_rad the yaw the reference starts from at
// x0's time (unset: x0's own yaw, which leaves heading errors uncorrected).
std::vector<Vector13> make_reference(const Vector13& x0, const Command& command, double height_m, int horizon_steps,
                                     double dt_s, double pitch_rad = 0.0, std::optional<double> heading_rad = {});

}  // namespace quadsim::mpc
