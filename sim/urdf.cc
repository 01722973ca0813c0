#include "sim/urdf.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <console_bridge/console.h>
#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

#include "core/input_error.h"

namespace quadsim::sim {
namespace {

// urdfdom reports its errors through console_bridge; keep them for our message.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) last_error_ = text;
  }
  const std::string& last_error() const { return last_error_; }

 private:
  std::string last_error_;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  T.linear() = Quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).normalized().toRotationMatrix();
  return T;
}

std::filesystem::path resolve_mesh(const std::filesystem::path& urdf_dir, std::string filename) {
  const std::string kPackage = "package://";
  if (filename.rfind(kPackage, 0) == 0) filename = filename.substr(kPackage.size());
  std::filesystem::path p(filename);
  if (p.is_relative()) p = urdf_dir / p;
  return p.lexically_normal();
}

Shape to_shape(const urdf::Geometry& geometry, const urdf::Pose& origin, const std::filesystem::path& file,
               const std::string& where) {
  Shape s;
  s.T_LS = to_isometry(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      s.type = Shape::Type::kBox;
      s.box_size = Vec3(box.dim.x, box.dim.y, box.dim.z);
      if (!(s.box_size.minCoeff() > 0.0))
        throw input_error(file.string(), where + " box size", "expected positive extents");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(geometry);
      s.type = Shape::Type::kCylinder;
      s.radius = cyl.radius;
      s.length = cyl.length;
      if (!(s.radius > 0.0 && s.length > 0.0))
        throw input_error(file.string(), where + " cylinder", "expected positive radius and length");
      break;
    }
    case urdf::Geometry::SPHERE: {
      s.type = Shape::Type::kSphere;
      s.radius = static_cast<const urdf::Sphere&>(geometry).radius;
      if (!(s.radius >= 0.0)) throw input_error(file.string(), where + " sphere", "expected radius >= 0");
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      s.type = Shape::Type::kMesh;
      s.mesh = resolve_mesh(file.parent_path(), mesh.filename);
      s.mesh_scale = Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      if (!std::filesystem::exists(s.mesh))
        throw input_error(file.string(), where + " mesh '" + mesh.filename + "'",
                          "file not found (looked for " + s.mesh.string() + ")");
      break;
    }
  }
  return s;
}

LinkDescription to_link(const urdf::Link& link, const std::filesystem::path& file) {
  LinkDescription out;
  out.name = link.name;
  const std::string where = "link '" + link.name + "'";
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    out.mass_kg = in.mass;
    out.T_LI = to_isometry(in.origin);
    out.inertia_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!std::isfinite(in.mass) || in.mass < 0.0) {
      std::ostringstream value;
      value << in.mass;
      throw input_error(file.string(), where + " inertial mass", "value " + value.str() + ", expected a finite mass >= 0 kg");
    }
    if (!out.inertia_I.allFinite())
      throw input_error(file.string(), where + " inertia", "expected finite entries");
    const double kInertiaTolerance = 1e-12;  // rounding in printed tensors
    if (Eigen::SelfAdjointEigenSolver<Mat3>(out.inertia_I).eigenvalues().minCoeff() < -kInertiaTolerance)
      throw input_error(file.string(), where + " inertia", "expected a positive semi-definite tensor");
  }
  for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
    const auto& c = link.collision_array[i];
    if (c && c->geometry) out.collisions.push_back(to_shape(*c->geometry, c->origin, file, where + " collision"));
  }
  for (std::size_t i = 0; i < link.visual_array.size(); ++i) {
    const auto& v = link.visual_array[i];
    if (!v || !v->geometry) continue;
    Shape s = to_shape(*v->geometry, v->origin, file, where + " visual");
    if (v->material) s.rgba = Eigen::Vector4d(v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a);
    out.visuals.push_back(std::move(s));
  }
  return out;
}

JointDescription to_joint(const urdf::Joint& joint, const std::filesystem::path& file) {
  JointDescription out;
  out.name = joint.name;
  const std::string where = "joint '" + joint.name + "'";
  switch (joint.type) {
    case urdf::Joint::REVOLUTE: out.type = JointDescription::Type::kRevolute; break;
    case urdf::Joint::CONTINUOUS: out.type = JointDescription::Type::kContinuous; break;
    case urdf::Joint::FIXED: out.type = JointDescription::Type::kFixed; break;
    default:
      throw input_error(file.string(), where + " type", "unsupported; expected revolute, continuous or fixed");
  }
  out.T_PJ = to_isometry(joint.parent_to_joint_origin_transform);
  out.axis_J = Vec3(joint.axis.x, joint.axis.y, joint.axis.z);
  if (out.type != JointDescription::Type::kFixed) {
    if (!(out.axis_J.norm() > 0.0)) throw input_error(file.string(), where + " axis", "expected a non-zero axis");
    out.axis_J.normalize();
  }
  if (joint.limits) {
    out.effort_Nm = joint.limits->effort;
    out.velocity_rps = joint.limits->velocity;
    // urdfdom reports [0, 0] for continuous joints: they have no position limits.
    if (out.type == JointDescription::Type::kRevolute) {
      out.has_position_limits = true;
      out.lower_rad = joint.limits->lower;
      out.upper_rad = joint.limits->upper;
      if (!(out.lower_rad <= out.upper_rad))
        throw input_error(file.string(), where + " limit", "expected lower <= upper");
    }
  }
  return out;
}

}  // namespace

RobotDescription load_urdf(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw input_error(file, "urdf", "cannot open file");
  std::stringstream xml;
  xml << in.rdbuf();

  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedLog log;
    model = urdf::parseURDF(xml.str());
    if (!model) {
      const std::string why = log.last_error().empty() ? "not a valid URDF" : log.last_error();
      throw input_error(file, "urdf", why);
    }
  }
  const auto root = model->getRoot();
  if (!root) throw input_error(file, "urdf", "no root link");

  RobotDescription out;
  out.name = model->getName();
  out.source = std::filesystem::absolute(path);

  // Depth first from the root, children by name, so the order is deterministic.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& link, int parent_joint) {
    LinkDescription ld = to_link(link, path);
    ld.parent_joint = parent_joint;
    const int link_index = static_cast<int>(out.links.size());
    out.links.push_back(std::move(ld));
    std::vector<urdf::JointSharedPtr> children = link.child_joints;
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const auto& j : children) {
      JointDescription jd = to_joint(*j, path);
      jd.parent_link = link_index;
      const int joint_index = static_cast<int>(out.joints.size());
      out.joints.push_back(std::move(jd));
      const auto child = model->getLink(j->child_link_name);
      if (!child) throw input_error(file, "joint '" + j->name + "' child", "link '" + j->child_link_name + "' not found");
      out.joints[joint_index].child_link = static_cast<int>(out.links.size());
      visit(*child, joint_index);
    }
  };
  visit(*root, -1);

  std::vector<urdf::LinkSharedPtr> all_links;
  model->getLinks(all_links);
  if (all_links.size() != out.links.size())
    throw input_error(file, "urdf", "joint tree does not reach every link from root '" + root->name + "'");
  return out;
}

}  // namespace quadsim::sim
