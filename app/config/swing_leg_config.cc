#include "app/config/swing_leg_config.h"

#include <exception>
#include <sstream>

#include "controllers/swing/circle_reference.h"

namespace quadsim::app {
namespace {

// Circle samples checked for reach: 0.1 deg apart.
constexpr int kReachSamples = 3600;

std::string vec_text(const Vec3& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

}  // namespace

ThesisLegParams swing_leg_params(ThesisInertia inertia, ThesisDynamicsModel model) {
  return inertia == ThesisInertia::kRod ? thesis_leg_params_rod(model) : thesis_leg_params_isotropic(model);
}

std::optional<config::Problem> SwingLegConfig::check() const {
  if (plant == SwingPlantKind::kBullet && urdf.path.empty())
    return config::Problem{"urdf", "missing; plant bullet needs the leg's URDF (e.g. robots/thesis_leg/thesis_leg_isotropic.urdf)"};
  if (plant == SwingPlantKind::kBullet && joints.size() != kJointsPerLeg)
    return config::Problem{"joints", "has " + std::to_string(joints.size()) + " names; expected 3 (abduction, hip, knee)"};
  // Every point of the circle must be reachable and off the singularities, for the controller's leg.
  const ThesisLeg leg(swing_leg_params(inertia, controller_dynamics));
  const swing::CircleParams& circle = reference.circle;
  for (int i = 0; i < kReachSamples; ++i) {
    const swing::FootReference f = swing::circle_foot_reference(circle, circle.period_s * i / kReachSamples);
    try {
      swing::reference_from_foot(leg, f, reference.knee_branch);
    } catch (const std::exception& e) {
      return config::Problem{"reference", "circle centre_m " + vec_text(circle.centre_0) + ", radius_m " +
                                              std::to_string(circle.radius_m) + " passes " + vec_text(f.p_0) +
                                              ", which the leg cannot follow (" + e.what() +
                                              "); expected a circle inside the reach, away from the straight knee"};
    }
  }
  return std::nullopt;
}

}  // namespace quadsim::app
