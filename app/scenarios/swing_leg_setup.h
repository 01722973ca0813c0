// The single-leg swing experiment's inputs (thesis Sect. 3.2): the leg's
// plant (its exact analytic model or its URDF in Bullet), the controller's
// leg model, the circle and the law, loaded and checked.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/config/run_config.h"
#include "controllers/leg/thesis_leg.h"
#include "controllers/swing/analytic_leg_plant.h"
#include "controllers/swing/circle_reference.h"
#include "controllers/swing/swing_controller.h"

namespace quadsim::app {

// A plant: one leg with a fixed base, stepped at dt under held torques.
class SwingPlant {
 public:
  virtual ~SwingPlant() = default;
  virtual void reset(const Vec3& q) = 0;
  virtual void step(const Vec3& tau) = 0;
  virtual swing::LegJointState state() const = 0;
  virtual Vec3 foot_position_0() const = 0;
};

// Everything a run needs, loaded and checked.
struct SwingSetup {
  std::unique_ptr<ThesisLeg> controller_model;
  std::unique_ptr<SwingPlant> plant;
  swing::CircleParams circle;
  KneeBranch branch = KneeBranch::kBackward;
  swing::SwingParams law;
  std::string title;
};

// The swing_leg scenario's log.csv channels (app/scenarios/scenario_swing_leg.cc).
std::vector<std::string> swing_channels();

// Throws InputError for a URDF without the named joints or foot; the section's
// own rules (SwingLegConfig::check: a URDF named, the circle within reach) were
// made when the config was read.
SwingSetup load_swing_setup(const RunConfig& config, const std::filesystem::path& config_file);
// The law's name with its gains, for titles and the summary.
std::string law_name(const SwingLegConfig& c);

}  // namespace quadsim::app
