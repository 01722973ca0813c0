#include "app/scenarios/locomotion_log.h"

#include "app/run/run.h"
#include "core/rotation.h"

namespace quadsim::app {
namespace {

void append_seen_state(const RobotState& seen, std::vector<double>& row) {
  const Vec3 rpy = rpy_from_rotation(seen.base.R_WB.toRotationMatrix());
  row.push_back(seen.base.p_W.z());
  row.push_back(rpy.x());
  row.push_back(rpy.y());
  for (int i = 0; i < 3; ++i) row.push_back(seen.base.v_W[i]);
}

}  // namespace

std::vector<std::string> locomotion_channels() {
  std::vector<std::string> c = state_channels();
  // mpc_*_count and the legs' *_early_contact_bool / *_lost_contact_bool cover every step since the previous row.
  for (const char* k : {"cmd_vx_mps", "cmd_vy_mps", "cmd_wz_rps", "height_ref_m", "pitch_ref_rad", "heading_ref_rad", "mpc_solves_count",
                        "mpc_iterations_count"})
    c.emplace_back(k);
  // What the controller was given: the truth unless `estimation` adds noise.
  for (const char* k : {"seen_base_z_m", "seen_base_roll_rad", "seen_base_pitch_rad", "seen_base_vx_mps",
                        "seen_base_vy_mps", "seen_base_vz_mps"})
    c.emplace_back(k);
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    for (const char* k : {"_stance_bool", "_scheduled_stance_bool", "_searching_bool", "_early_contact_bool",
                          "_lost_contact_bool"})
      c.push_back(l + k);
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_f_mpc_" + axis + "_N");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foot_ref_" + axis + "_m");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foothold_" + axis + "_m");
    for (const char* j : {"abduction", "hip", "knee"}) c.push_back(l + "_" + j + "_q_ref_rad");
  }
  // The disturbances: the push on the base (world frame; the largest since the previous row)
  // and the ground's height under the base origin.
  for (const char* k : {"push_fx_N", "push_fy_N", "push_fz_N", "terrain_z_m"}) c.emplace_back(k);
  return c;
}

void EventsSinceRow::add(const LocomotionDiagnostics& d) {
  if (d.mpc_solved_this_step) {
    ++mpc_solves;
    mpc_iterations += d.mpc_iterations;
  }
  for (Leg leg : kAllLegs) {
    early[index(leg)] = early[index(leg)] || d.legs[index(leg)].early_contact_event;
    lost[index(leg)] = lost[index(leg)] || d.legs[index(leg)].lost_contact_event;
  }
}

void append_diagnostics(const Command& cmd, const RobotState& seen, const LocomotionDiagnostics& d,
                        EventsSinceRow& events, std::vector<double>& row) {
  row.push_back(cmd.vx_mps);
  row.push_back(cmd.vy_mps);
  row.push_back(cmd.wz_rps);
  row.push_back(d.height_ref_m);
  row.push_back(d.pitch_ref_rad);
  row.push_back(d.heading_ref_rad);
  row.push_back(events.mpc_solves);
  row.push_back(events.mpc_iterations);
  append_seen_state(seen, row);
  for (Leg leg : kAllLegs) {
    const LegDiagnostics& l = d.legs[index(leg)];
    row.push_back(l.phase == LegPhase::kStance);
    row.push_back(l.scheduled == LegPhase::kStance);
    row.push_back(l.searching);
    row.push_back(events.early[index(leg)]);
    row.push_back(events.lost[index(leg)]);
    for (int i = 0; i < 3; ++i) row.push_back(l.f_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.p_ref_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.foothold_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.q_ref[i]);
  }
}

}  // namespace quadsim::app
