// Shared test fixtures: every leg model under test, with the joint ranges to sample.
#pragma once

#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "controllers/leg/chain_leg.h"
#include "controllers/leg/thesis_leg.h"
#include "laikago_figures.h"

namespace quadsim::test {

struct Range {
  double lo, hi;
};

struct LegCase {
  std::string name;
  std::unique_ptr<const LegModel> model;
  Range q1, q2;
  Range q3_backward, q3_forward;  // knee ranges strictly inside each branch
};

inline std::vector<LegCase> all_leg_cases() {
  std::vector<LegCase> cases;
  const Range thesis_q1{-0.8, 0.8}, thesis_q2{-1.2, 1.2};
  cases.push_back({"thesis isotropic (appendix)",
                   std::make_unique<ThesisLeg>(thesis_leg_params_isotropic(ThesisDynamicsModel::kAppendix)),
                   thesis_q1, thesis_q2, {0.2, 2.6}, {-2.6, -0.2}});
  cases.push_back({"thesis rod (exact)",
                   std::make_unique<ThesisLeg>(thesis_leg_params_rod(ThesisDynamicsModel::kExact)), thesis_q1,
                   thesis_q2, {0.2, 2.6}, {-2.6, -0.2}});
  cases.push_back({"thesis rod (appendix)",
                   std::make_unique<ThesisLeg>(thesis_leg_params_rod(ThesisDynamicsModel::kAppendix)), thesis_q1,
                   thesis_q2, {0.2, 2.6}, {-2.6, -0.2}});
  for (Leg leg : kAllLegs) {
    // Backward branch: q3 in (-2.63, 0.51); the joint range is [-2.164, 0].
    cases.push_back({"Laikago " + std::string(name(leg)), std::make_unique<ChainLeg>(laikago_leg_params(leg)), {-0.8, 0.9},
                     {-1.2, 2.0}, {-2.1, 0.3}, {0.8, 2.6}});
  }
  // Mirrored joint senses (a description with pitch and knee about -y): the same leg with q2, q3 negated.
  LegChainParams flipped = laikago_leg_params(Leg::FR);
  flipped.hip_pitch_axis_sign = -1.0;
  flipped.knee_axis_sign = -1.0;
  cases.push_back({"Laikago FR, pitch and knee about -y", std::make_unique<ChainLeg>(flipped), {-0.8, 0.9},
                   {-2.0, 1.2}, {-0.3, 2.1}, {-2.6, -0.8}});
  return cases;
}

inline double sample(std::mt19937& rng, Range r) {
  return std::uniform_real_distribution<double>(r.lo, r.hi)(rng);
}

inline Vec3 random_configuration(std::mt19937& rng, const LegCase& c) {
  const bool backward = std::uniform_int_distribution<int>(0, 1)(rng) == 0;
  return {sample(rng, c.q1), sample(rng, c.q2), sample(rng, backward ? c.q3_backward : c.q3_forward)};
}

inline Vec3 random_vector(std::mt19937& rng, double magnitude) {
  std::uniform_real_distribution<double> u(-magnitude, magnitude);
  return {u(rng), u(rng), u(rng)};
}

// Central difference of a vector-valued function of q, column by column.
template <typename F>
Mat3 central_difference_jacobian(F f, const Vec3& q, double h) {
  Mat3 J;
  for (int j = 0; j < 3; ++j) {
    const Vec3 dq = h * Vec3::Unit(j);
    J.col(j) = (f(q + dq) - f(q - dq)) / (2.0 * h);
  }
  return J;
}

}  // namespace quadsim::test
