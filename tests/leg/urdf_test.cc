// The robot descriptions the Bullet cross-check loads must describe exactly the
// analytic legs: robots/thesis_leg/*.urdf = ThesisLeg, robots/laikago/laikago.urdf
// = laikago_leg_params().
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "tests/leg/leg_fixtures.h"
#include "laikago_figures.h"

namespace quadsim::test {
namespace {

// The URDFs hold the shortest round-trip decimal of each double the model computes.
constexpr double kUrdfTol = 0.0;
// Same chain, same arithmetic: dynamics agree to the last bits of O(0.1) entries.
constexpr double kSameChainTol = 1e-15;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The whole element <tag name="name" ...> ... </tag>.
std::string element(const std::string& xml, const std::string& tag, const std::string& name) {
  const std::regex re("<" + tag + "\\s+name=\"" + name + "\"[^>]*>[\\s\\S]*?</" + tag + ">");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) throw std::runtime_error("no <" + tag + " name=\"" + name + "\">");
  return m[0];
}

// The first <tag> ... </tag> block inside `xml`.
std::string block(const std::string& xml, const std::string& tag) {
  const std::regex re("<" + tag + ">[\\s\\S]*?</" + tag + ">");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) throw std::runtime_error("no <" + tag + ">");
  return m[0];
}

// Attribute `attr` of the first <tag .../> inside `xml`.
std::string attribute(const std::string& xml, const std::string& tag, const std::string& attr) {
  const std::regex re("<" + tag + "\\b[^>]*\\b" + attr + "=\"([^\"]*)\"");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) throw std::runtime_error("no " + tag + "@" + attr);
  return m[1];
}

Vec3 vec3(const std::string& text) {
  std::istringstream s(text);
  Vec3 v;
  s >> v.x() >> v.y() >> v.z();
  return v;
}

double number(const std::string& text) { return std::stod(text); }

RigidBody inertial_body(const std::string& link_xml) {
  const std::string inertial = block(link_xml, "inertial");
  REQUIRE(vec3(attribute(inertial, "origin", "rpy")) == Vec3::Zero());
  RigidBody body;
  body.mass = number(attribute(inertial, "mass", "value"));
  body.com = vec3(attribute(inertial, "origin", "xyz"));
  const auto I = [&](const char* a) { return number(attribute(inertial, "inertia", a)); };
  body.inertia << I("ixx"), I("ixy"), I("ixz"), I("ixy"), I("iyy"), I("iyz"), I("ixz"), I("iyz"), I("izz");
  return body;
}

ChainGeometry chain_from_urdf(const std::string& xml) {
  ChainGeometry chain;
  const std::array<std::string, 3> parents = {"base", "link1", "link2"};
  for (std::size_t j = 0; j < 3; ++j) {
    const std::string index = std::to_string(j + 1);
    const std::string joint = element(xml, "joint", "joint" + index);
    REQUIRE(attribute(joint, "joint", "type") == "revolute");
    REQUIRE(attribute(joint, "parent", "link") == parents[j]);
    REQUIRE(attribute(joint, "child", "link") == "link" + index);
    REQUIRE(vec3(attribute(joint, "origin", "rpy")) == Vec3::Zero());
    REQUIRE(number(attribute(joint, "limit", "effort")) == 1000.0);
    chain.joint_origin[j] = vec3(attribute(joint, "origin", "xyz"));
    chain.joint_axis[j] = vec3(attribute(joint, "axis", "xyz"));

    chain.links[j] = inertial_body(element(xml, "link", "link" + index));
  }
  const std::string foot_joint = element(xml, "joint", "foot_joint");
  REQUIRE(attribute(foot_joint, "joint", "type") == "fixed");
  REQUIRE(attribute(foot_joint, "parent", "link") == "link3");
  REQUIRE(attribute(foot_joint, "child", "link") == "foot");
  chain.foot = vec3(attribute(foot_joint, "origin", "xyz"));
  // The foot is massless; the base is static.
  CHECK(element(xml, "link", "foot").find("<inertial") == std::string::npos);
  CHECK(element(xml, "link", "base").find("<inertial") == std::string::npos);
  return chain;
}

void require_same_chain(const ChainGeometry& a, const ChainGeometry& b) {
  for (std::size_t j = 0; j < 3; ++j) {
    INFO("joint/link " << j + 1);
    CHECK((a.joint_origin[j] - b.joint_origin[j]).cwiseAbs().maxCoeff() <= kUrdfTol);
    CHECK((a.joint_axis[j] - b.joint_axis[j]).cwiseAbs().maxCoeff() <= kUrdfTol);
    CHECK(std::abs(a.links[j].mass - b.links[j].mass) <= kUrdfTol);
    CHECK((a.links[j].com - b.links[j].com).cwiseAbs().maxCoeff() <= kUrdfTol);
    CHECK((a.links[j].inertia - b.links[j].inertia).cwiseAbs().maxCoeff() <= kUrdfTol);
  }
  CHECK((a.foot - b.foot).cwiseAbs().maxCoeff() <= kUrdfTol);
}

TEST_CASE("leg: Thesis-leg URDFs match ThesisLeg exactly", "[leg][urdf]") {
  const std::map<std::string, ThesisLegParams> files = {
      {"thesis_leg_isotropic.urdf", thesis_leg_params_isotropic(ThesisDynamicsModel::kExact)},
      {"thesis_leg_rod.urdf", thesis_leg_params_rod(ThesisDynamicsModel::kExact)},
  };
  for (const auto& [file, params] : files) {
    INFO(file);
    const ChainGeometry urdf = chain_from_urdf(read_file(std::string(QUADSIM_SOURCE_DIR) + "/robots/thesis_leg/" + file));
    const ThesisLeg leg(params);
    require_same_chain(urdf, leg.chain());
    // And therefore the same dynamics at any state.
    const Vec3 q(0.3, -0.7, 1.1), qd(1.0, -2.0, 3.0);
    const ChainFrames f = chain_frames(urdf, q);
    CHECK((chain_mass_matrix(urdf, f) - leg.mass_matrix(q)).cwiseAbs().maxCoeff() < kSameChainTol);
    CHECK((chain_foot_jacobian(f) - leg.jacobian(q)).cwiseAbs().maxCoeff() < kSameChainTol);
    CHECK((christoffel_coriolis(chain_mass_matrix_derivatives(urdf, f), qd) - leg.coriolis(q, qd)).cwiseAbs().maxCoeff() < kSameChainTol);
  }
}

TEST_CASE("leg: Laikago defaults equal robots/laikago/laikago.urdf", "[leg][urdf]") {
  // combine() re-adds the toe to the calf: a few roundings of O(0.01) numbers.
  constexpr double kCombineTol = 1e-15;
  const std::string xml = read_file(std::string(QUADSIM_SOURCE_DIR) + "/robots/laikago/laikago.urdf");
  for (Leg leg : kAllLegs) {
    const std::string prefix(name(leg));
    INFO(prefix);
    const LegChainParams p = laikago_leg_params(leg);
    const std::string abduction = element(xml, "joint", prefix + "_abduction");
    const std::string hip = element(xml, "joint", prefix + "_hip");
    const std::string knee = element(xml, "joint", prefix + "_knee");
    const std::string toe = element(xml, "joint", prefix + "_toe_joint");
    for (const std::string* joint : {&abduction, &hip, &knee, &toe})
      REQUIRE(vec3(attribute(*joint, "origin", "rpy")) == Vec3::Zero());  // body-aligned joint frames
    CHECK(vec3(attribute(abduction, "origin", "xyz")) == p.p_BH);
    CHECK(vec3(attribute(abduction, "axis", "xyz")) == p.abduction_axis_sign * Vec3::UnitX());
    CHECK(vec3(attribute(hip, "origin", "xyz")) == p.p_hip_to_pitch);
    CHECK(vec3(attribute(hip, "axis", "xyz")) == p.hip_pitch_axis_sign * Vec3::UnitY());
    CHECK(vec3(attribute(knee, "origin", "xyz")) == p.p_pitch_to_knee);
    CHECK(vec3(attribute(knee, "axis", "xyz")) == p.knee_axis_sign * Vec3::UnitY());
    CHECK(vec3(attribute(toe, "origin", "xyz")) == p.p_knee_to_toe);

    const RigidBody hip_motor = inertial_body(element(xml, "link", prefix + "_hip_motor"));
    const RigidBody upper_leg = inertial_body(element(xml, "link", prefix + "_upper_leg"));
    RigidBody toe_body = inertial_body(element(xml, "link", prefix + "_toe"));
    toe_body.com += p.p_knee_to_toe;  // into the calf frame
    const RigidBody lower_leg = combine(inertial_body(element(xml, "link", prefix + "_lower_leg")), toe_body);
    for (const auto& [urdf, model] : {std::pair{hip_motor, p.hip_motor}, std::pair{upper_leg, p.upper_leg},
                                      std::pair{lower_leg, p.lower_leg}}) {
      CHECK(std::abs(urdf.mass - model.mass) <= kCombineTol);
      CHECK((urdf.com - model.com).cwiseAbs().maxCoeff() <= kCombineTol);
      CHECK((urdf.inertia - model.inertia).cwiseAbs().maxCoeff() <= kCombineTol);
    }
  }
}

}  // namespace
}  // namespace quadsim::test
