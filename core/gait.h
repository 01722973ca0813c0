// A gait as data (thesis Table 3.2's columns): what a command names and the
// scheduler in controllers/locomotion/gait.h runs.
#pragma once

#include <string>

#include "core/types.h"

namespace quadsim {

enum class LegPhase { kSwing, kStance };

struct Gait {
  std::string name;
  PerLeg<double> duty_factor{};     // stance fraction of the cycle, (0, 1]
  PerLeg<double> initial_phase{};   // phase0, [0, 1)
  PerLeg<LegPhase> initial_state{};
  double stance_duration_s = 0.3;   // Sect. 3.1

  double cycle_s(Leg leg) const { return stance_duration_s / duty_factor[index(leg)]; }
  double swing_duration_s(Leg leg) const { return cycle_s(leg) - stance_duration_s; }
};

}  // namespace quadsim
