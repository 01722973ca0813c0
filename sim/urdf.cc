#include "sim/urdf.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string_view>
#include <tuple>
#include <vector>

#include <console_bridge/console.h>
#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

#include "core/input_error.h"
#include "sim/mesh.h"

namespace quadsim::sim {
namespace {

// Shortest text that reads back to the same double.
std::string shortest(double x) {
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), result.ptr);
}

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

// urdfdom reports problems through console_bridge and often carries on (a link
// whose inertial fails to parse is kept without it); every warning or error
// it logs is therefore kept here and becomes an InputError.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_.push_back(text);
  }
  // All messages in order, each once (urdfdom logs an undefined material twice), "; "-separated;
  // empty when urdfdom reported nothing.
  std::string joined() const {
    std::string out;
    std::set<std::string> seen;
    for (const auto& m : messages_) {
      if (!seen.insert(m).second) continue;
      out += (out.empty() ? "" : "; ") + m;
      // urdfdom's words say what is wrong, not what it would accept.
      if (m.find("material '") != std::string::npos && m.find("' undefined") != std::string::npos)
        out += " (expected <material name=\"...\"><color rgba=\"r g b a\"/></material> under <robot>, "
               "or a <color> inside the visual's <material>)";
    }
    return out;
  }

 private:
  std::vector<std::string> messages_;
};

// An open file descriptor, closed on scope exit.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// What a non-regular file is, for the message.
const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The whole of a regular file of at most max_bytes. O_NONBLOCK keeps open()
// from waiting for a FIFO's writer; fstat on the open descriptor decides, so a
// file swapped after a check cannot slip through.
std::string read_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes, const std::string& file,
                              const std::string& where) {
  const Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) throw input_error(file, where, std::string("cannot open file (") + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0)
    throw input_error(file, where, std::string("cannot stat file (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    throw input_error(file, where, std::string("is ") + file_kind(st.st_mode) + "; expected a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw input_error(
        file, where,
        "is " + std::to_string(st.st_size) + " bytes; the limit is " + std::to_string(max_bytes) + " bytes");
  std::string out;
  std::array<char, 1 << 16> buf;
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw input_error(file, where, std::string("cannot read file (") + std::strerror(errno) + ")");
    if (n == 0) break;
    out.append(buf.data(), static_cast<std::size_t>(n));
    if (out.size() > max_bytes)  // grew while being read
      throw input_error(file, where, "is more than " + std::to_string(max_bytes) + " bytes (the limit)");
  }
  return out;
}

// ---- A one-pass scan of the XML before any parser sees it -------------------
// tinyxml2 recurses once per nesting level, and urdfdom drops what it cannot
// read, so the scan bounds the depth and checks every numeric URDF attribute.
// It reads tags, attributes, comments, CDATA, processing instructions and
// declarations; text content is skipped.

// Numeric attributes of URDF elements, and how many numbers each holds.
struct NumericElement {
  std::string_view element;
  int count;
  std::array<std::string_view, 6> attributes;
};
constexpr std::array<NumericElement, 15> kNumericElements = {{
    {"origin", 3, {"xyz", "rpy"}},
    {"mass", 1, {"value"}},
    {"inertia", 1, {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}},
    {"box", 3, {"size"}},
    {"cylinder", 1, {"radius", "length"}},
    {"sphere", 1, {"radius"}},
    {"capsule", 1, {"radius", "length"}},
    {"mesh", 3, {"scale"}},
    {"color", 4, {"rgba"}},
    {"axis", 3, {"xyz"}},
    {"limit", 1, {"lower", "upper", "effort", "velocity"}},
    {"dynamics", 1, {"damping", "friction"}},
    {"mimic", 1, {"multiplier", "offset"}},
    {"calibration", 1, {"rising", "falling", "reference_position"}},
    {"safety_controller", 1, {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"}},
}};

// How many numbers `attribute` of `element` holds; 0 for a non-numeric one.
int numeric_count(std::string_view element, std::string_view attribute) {
  for (const auto& e : kNumericElements)
    if (e.element == element)
      for (const auto& a : e.attributes)
        if (!a.empty() && a == attribute) return e.count;
  return 0;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// True when `text` is `count` whitespace-separated finite numbers.
bool finite_numbers(std::string_view text, int count) {
  int found = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i == text.size()) break;
    std::size_t end = i;
    while (end < text.size() && !is_space(text[end])) ++end;
    std::string_view piece = text.substr(i, end - i);
    if (piece.size() > 1 && piece[0] == '+' && piece[1] != '-') piece.remove_prefix(1);  // urdfdom reads "+1"
    double x = 0.0;
    const auto [ptr, ec] = std::from_chars(piece.data(), piece.data() + piece.size(), x);
    if (ec != std::errc() || ptr != piece.data() + piece.size() || !std::isfinite(x)) return false;
    ++found;
    i = end;
  }
  return found == count;
}

class XmlScan {
 public:
  // urdf: also count links and check the URDF numeric attributes (false for meshes).
  XmlScan(const std::string& file, std::string_view xml, bool urdf) : file_(file), xml_(xml), urdf_(urdf) {}

  void run() {
    while (pos_ < xml_.size()) {
      const std::size_t lt = xml_.find('<', pos_);
      if (lt == std::string_view::npos) return;
      pos_ = lt;
      if (starts("<!--"))
        skip_past(lt, "-->", "unterminated comment");
      else if (starts("<![CDATA["))
        skip_past(lt, "]]>", "unterminated CDATA section");
      else if (starts("<?"))
        skip_past(lt, "?>", "unterminated processing instruction");
      else if (starts("<!"))
        skip_declaration(lt);
      else if (starts("</"))
        end_tag(lt);
      else
        start_tag(lt);
    }
  }

 private:
  bool starts(std::string_view s) const { return xml_.substr(pos_, s.size()) == s; }

  InputError error(std::size_t at, const std::string& problem) const {
    const auto line = 1 + std::count(xml_.begin(), xml_.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    return input_error(file_, "line " + std::to_string(line), problem);
  }

  void skip_past(std::size_t at, std::string_view end, const char* problem) {
    const std::size_t e = xml_.find(end, pos_ + 2);
    if (e == std::string_view::npos) throw error(at, problem);
    pos_ = e + end.size();
  }

  // <!DOCTYPE ...> and the like end at the first '>', as tinyxml2 reads them, so
  // that elements it sees after that '>' are counted here too.
  void skip_declaration(std::size_t at) {
    const std::size_t gt = xml_.find('>', pos_);
    if (gt == std::string_view::npos) throw error(at, "unterminated declaration");
    pos_ = gt + 1;
  }

  void end_tag(std::size_t at) {
    const std::size_t gt = xml_.find('>', pos_);
    if (gt == std::string_view::npos) throw error(at, "unterminated end tag");
    if (!open_.empty()) {
      open_.pop_back();
      owners_.pop_back();
    }
    pos_ = gt + 1;
  }

  std::string_view name_at(std::size_t& i) const {
    const std::size_t begin = i;
    while (i < xml_.size() && !is_space(xml_[i]) && xml_[i] != '/' && xml_[i] != '>' && xml_[i] != '=') ++i;
    return xml_.substr(begin, i - begin);
  }
  void skip_space(std::size_t& i) const {
    while (i < xml_.size() && is_space(xml_[i])) ++i;
  }

  void start_tag(std::size_t at) {
    std::size_t i = pos_ + 1;
    const std::string_view element = name_at(i);
    if (element.empty()) throw error(at, "malformed tag");
    if (static_cast<int>(open_.size()) + 1 > kMaxXmlDepth)
      throw error(at, "XML nested deeper than " + std::to_string(kMaxXmlDepth) + " elements (the limit)");
    if (urdf_ && open_.size() == 1 && element == "link" && ++links_ > kMaxUrdfLinks)
      throw error(at, "more than " + std::to_string(kMaxUrdfLinks) + " links (the limit)");

    std::vector<std::pair<std::string_view, std::string_view>> attributes;
    bool self_closing = false;
    for (;;) {
      skip_space(i);
      if (i >= xml_.size()) throw error(at, "unterminated tag <" + std::string(element) + ">");
      if (xml_[i] == '>') {
        ++i;
        break;
      }
      if (xml_[i] == '/' && i + 1 < xml_.size() && xml_[i + 1] == '>') {
        self_closing = true;
        i += 2;
        break;
      }
      const std::string_view attribute = name_at(i);
      skip_space(i);
      if (attribute.empty() || i >= xml_.size() || xml_[i] != '=')
        throw error(at, "malformed attribute in <" + std::string(element) + ">");
      ++i;
      skip_space(i);
      if (i >= xml_.size() || (xml_[i] != '"' && xml_[i] != '\''))
        throw error(at, "unquoted attribute value in <" + std::string(element) + ">");
      const std::size_t close = xml_.find(xml_[i], i + 1);
      if (close == std::string_view::npos)
        throw error(at, "unterminated attribute value in <" + std::string(element) + ">");
      attributes.emplace_back(attribute, xml_.substr(i + 1, close - i - 1));
      i = close + 1;
    }

    // The link, joint or material this element belongs to ("" outside them).
    std::string owner = owners_.empty() ? "" : owners_.back();
    if (open_.size() == 1 && open_[0] == "robot" &&
        (element == "link" || element == "joint" || element == "material")) {
      owner = std::string(element) + " '";
      for (const auto& [a, v] : attributes)
        if (a == "name") owner += std::string(v);
      owner += "'";
    }
    if (urdf_ && !owner.empty()) {
      for (const auto& [attribute, value] : attributes) {
        const int count = numeric_count(element, attribute);
        if (count > 0 && !finite_numbers(value, count)) {
          std::string path;  // elements below the owner, e.g. "inertial/mass"
          for (std::size_t k = 2; k < open_.size(); ++k) path += std::string(open_[k]) + "/";
          path += std::string(element);
          throw input_error(file_, owner + " " + path + " " + std::string(attribute),
                            "value '" + std::string(value) + "' is not " +
                                (count == 1 ? "a finite number" : std::to_string(count) + " finite numbers"));
        }
      }
    }
    if (!self_closing) {
      open_.push_back(element);
      owners_.push_back(owner);
    }
    pos_ = i;
  }

  const std::string& file_;
  std::string_view xml_;
  bool urdf_;
  std::size_t pos_ = 0;
  std::size_t links_ = 0;               // <link> elements of the robot so far
  std::vector<std::string_view> open_;  // element names from the root down
  std::vector<std::string> owners_;     // the owner of each open element
};

// ---- From urdfdom's types to ours, with the value checks ------------------

// Principal moments of tensors printed to about 6 significant digits.
constexpr double kInertiaRelativeTolerance = 1e-6;

std::string format(const Vec3& v) {
  return "(" + shortest(v.x()) + ", " + shortest(v.y()) + ", " + shortest(v.z()) + ")";
}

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

bool is_collada(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".dae";
}

// What an inertia tensor can fail.
enum class InertiaProblem { kNone, kNotPositiveDefinite, kTriangle };

// Everything that reads the URDF's files shares this: the file for messages
// and the meshes already checked (a mesh is often named by many shapes).
struct Context {
  std::filesystem::path path;
  std::string file;
  std::set<std::filesystem::path> checked_meshes;
  // Links whose inertia fails a check (reported together once all are read), their principal moments.
  std::vector<std::tuple<std::string, InertiaProblem, Vec3>> bad_inertias;
};

// The mesh must be a regular file within the size limit (physics and renderer
// open it later, through assimp); COLLADA is XML, so its depth is bounded too.
void check_mesh(Context& c, const std::filesystem::path& mesh, const std::string& where, const std::string& named) {
  if (c.checked_meshes.count(mesh) > 0) return;
  struct stat st {};
  if (::stat(mesh.c_str(), &st) != 0)
    throw input_error(c.file, where + " mesh '" + named + "'", "file not found (looked for " + mesh.string() + ")");
  if (!S_ISREG(st.st_mode))
    throw input_error(c.file, where + " mesh '" + named + "'",
                      std::string("is ") + file_kind(st.st_mode) + "; expected a regular file (" + mesh.string() + ")");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxMeshBytes)
    throw input_error(
        c.file, where + " mesh '" + named + "'",
        "is " + std::to_string(st.st_size) + " bytes; the limit is " + std::to_string(kMaxMeshBytes) + " bytes");
  if (is_collada(mesh)) {
    const std::string text = read_regular_file(mesh, kMaxMeshBytes, mesh.string(), "mesh");
    XmlScan(mesh.string(), text, false).run();
  }
  // Read as physics, renderer and report will: a file that is no mesh is refused now, not after the run.
  try {
    read_mesh(mesh);
  } catch (const InputError& e) {
    throw input_error(c.file, where + " mesh '" + named + "'", e.what());
  }
  c.checked_meshes.insert(mesh);
}

Shape to_shape(Context& c, const urdf::Geometry& geometry, const urdf::Pose& origin, const std::string& where) {
  Shape s;
  s.T_LS = to_isometry(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      s.type = Shape::Type::kBox;
      s.box_size = Vec3(box.dim.x, box.dim.y, box.dim.z);
      if (!(s.box_size.minCoeff() > 0.0))
        throw input_error(c.file, where + " box size", "value " + format(s.box_size) + "; expected positive extents");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(geometry);
      s.type = Shape::Type::kCylinder;
      s.radius = cyl.radius;
      s.length = cyl.length;
      if (!(s.radius > 0.0 && s.length > 0.0))
        throw input_error(c.file, where + " cylinder",
                          "radius " + shortest(s.radius) + ", length " + shortest(s.length) +
                              "; expected positive radius and length");
      break;
    }
    case urdf::Geometry::SPHERE: {
      s.type = Shape::Type::kSphere;
      s.radius = static_cast<const urdf::Sphere&>(geometry).radius;
      if (!(s.radius >= 0.0))
        throw input_error(c.file, where + " sphere radius", "value " + shortest(s.radius) + "; expected >= 0");
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      s.type = Shape::Type::kMesh;
      s.mesh = resolve_mesh(c.path.parent_path(), mesh.filename);
      s.mesh_scale = Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      if (!(s.mesh_scale.cwiseAbs().minCoeff() > 0.0))
        throw input_error(c.file, where + " mesh scale",
                          "value " + format(s.mesh_scale) + "; expected non-zero factors");
      check_mesh(c, s.mesh, where, mesh.filename);
      break;
    }
  }
  return s;
}

// What each inertia problem expects.
constexpr const char* kInertiaExpected[] = {
    "", "expected a positive-definite tensor",
    "expected each at most the sum of the other two (triangle inequality)"};

// Positive-definite (or an ideal thin rod: one zero moment, two equal ones) and
// each principal moment at most the sum of the other two.
InertiaProblem check_inertia(const Vec3& m) {
  const double tolerance = kInertiaRelativeTolerance * m.cwiseAbs().maxCoeff();
  const bool thin_rod = std::abs(m(0)) <= tolerance && m(1) > tolerance && m(2) - m(1) <= tolerance;
  if (!(m(0) > tolerance) && !thin_rod) return InertiaProblem::kNotPositiveDefinite;
  if (!(m(0) + m(1) >= m(2) - tolerance)) return InertiaProblem::kTriangle;
  return InertiaProblem::kNone;
}

// Every link whose inertia fails, in one line: a generator's slip is seldom in one link only.
void report_inertia(const Context& c) {
  for (const InertiaProblem kind : {InertiaProblem::kNotPositiveDefinite, InertiaProblem::kTriangle}) {
    std::vector<std::pair<std::string, Vec3>> bad;
    for (const auto& [link, problem, moments] : c.bad_inertias)
      if (problem == kind) bad.emplace_back(link, moments);
    if (bad.empty()) continue;
    const std::string expected = kInertiaExpected[static_cast<int>(kind)];
    if (bad.size() == 1)
      throw input_error(c.file, quoted("link", bad[0].first) + " inertial/inertia",
                        "principal moments " + format(bad[0].second) + " kg m^2; " + expected);
    std::string links;
    for (const auto& [link, moments] : bad) links += (links.empty() ? "'" : ", '") + link + "' " + format(moments);
    throw input_error(c.file, "inertial/inertia of " + std::to_string(bad.size()) + " links",
                      "principal moments (kg m^2) " + links + "; " + expected + ", in each");
  }
}

LinkDescription to_link(Context& c, const urdf::Link& link) {
  LinkDescription out;
  out.name = link.name;
  const std::string where = quoted("link", link.name);
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    out.mass_kg = in.mass;
    out.T_LI = to_isometry(in.origin);
    out.inertia_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!(std::isfinite(in.mass) && in.mass > 0.0))
      throw input_error(c.file, where + " inertial/mass value",
                        "value " + shortest(in.mass) + "; expected a finite mass > 0 kg");
    if (!out.inertia_I.allFinite()) throw input_error(c.file, where + " inertial/inertia", "expected finite entries");
    const Vec3 moments = Eigen::SelfAdjointEigenSolver<Mat3>(out.inertia_I).eigenvalues();  // ascending
    if (const InertiaProblem problem = check_inertia(moments); problem != InertiaProblem::kNone)
      c.bad_inertias.emplace_back(link.name, problem, moments);
  }
  for (const auto& collision : link.collision_array)
    if (collision && collision->geometry)
      out.collisions.push_back(to_shape(c, *collision->geometry, collision->origin, where + " collision"));
  for (const auto& visual : link.visual_array) {
    if (!visual || !visual->geometry) continue;
    Shape s = to_shape(c, *visual->geometry, visual->origin, where + " visual");
    if (visual->material)
      s.rgba = Eigen::Vector4d(visual->material->color.r, visual->material->color.g, visual->material->color.b,
                               visual->material->color.a);
    out.visuals.push_back(std::move(s));
  }
  return out;
}

JointDescription to_joint(const Context& c, const urdf::Joint& joint) {
  JointDescription out;
  out.name = joint.name;
  const std::string where = quoted("joint", joint.name);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
      out.type = JointDescription::Type::kRevolute;
      break;
    case urdf::Joint::CONTINUOUS:
      out.type = JointDescription::Type::kContinuous;
      break;
    case urdf::Joint::FIXED:
      out.type = JointDescription::Type::kFixed;
      break;
    default:
      throw input_error(c.file, where + " type", "unsupported; expected revolute, continuous or fixed");
  }
  out.T_PJ = to_isometry(joint.parent_to_joint_origin_transform);
  out.axis_J = Vec3(joint.axis.x, joint.axis.y, joint.axis.z);
  if (out.type != JointDescription::Type::kFixed) {
    if (!(out.axis_J.norm() > 0.0))
      throw input_error(c.file, where + " axis xyz", "value " + format(out.axis_J) + "; expected a non-zero axis");
    out.axis_J.normalize();
  }
  if (joint.limits) {
    out.effort_Nm = joint.limits->effort;
    out.velocity_rps = joint.limits->velocity;
    if (!(out.effort_Nm >= 0.0))
      throw input_error(c.file, where + " limit effort", "value " + shortest(out.effort_Nm) + "; expected >= 0");
    if (!(out.velocity_rps >= 0.0))
      throw input_error(c.file, where + " limit velocity", "value " + shortest(out.velocity_rps) + "; expected >= 0");
    // urdfdom reports [0, 0] for continuous joints: they have no position limits.
    if (out.type == JointDescription::Type::kRevolute) {
      out.has_position_limits = true;
      out.lower_rad = joint.limits->lower;
      out.upper_rad = joint.limits->upper;
      if (!(out.lower_rad <= out.upper_rad))
        throw input_error(
            c.file, where + " limit",
            "lower " + shortest(out.lower_rad) + ", upper " + shortest(out.upper_rad) + "; expected lower <= upper");
    }
  }
  return out;
}

// ---- The joint tree, from urdfdom's flat maps (its own links are not trusted
// to form a tree: a self-loop or a cycle below the root passes its checks) ----

struct Tree {
  std::string root;
  std::map<std::string, std::vector<const urdf::Joint*>> child_joints;  // by parent link, joints by name
};

// The joints on the cycle above `link`, parent to child, as "'a' -> 'b'".
std::string cycle_above(const std::map<std::string, const urdf::Joint*>& parent_joint, std::string link) {
  std::map<std::string, std::size_t> seen;  // link -> position in chain
  std::vector<const urdf::Joint*> chain;    // child to parent
  while (seen.count(link) == 0) {
    seen[link] = chain.size();
    const urdf::Joint* j = parent_joint.at(link);
    chain.push_back(j);
    link = j->parent_link_name;
  }
  constexpr std::size_t kMaxNamed = 8;  // keep the message one readable line
  std::string out;
  std::size_t named = 0;
  for (std::size_t k = chain.size(); k-- > seen[link];) {
    if (named == kMaxNamed) {
      out += " -> ...";
      break;
    }
    out += (out.empty() ? "'" : " -> '") + chain[k]->name + "'";
    ++named;
  }
  return out;
}

Tree check_tree(const Context& c, const urdf::ModelInterface& model) {
  Tree tree;
  std::map<std::string, const urdf::Joint*> parent_joint;  // by child link
  for (const auto& [name, joint] : model.joints_) {
    const std::string& parent = joint->parent_link_name;
    const std::string& child = joint->child_link_name;
    if (parent == child)
      throw input_error(c.file, quoted("joint", name),
                        "parent and child are both " + quoted("link", child) + " (a self-loop); expected a tree");
    if (model.links_.count(parent) == 0)
      throw input_error(c.file, quoted("joint", name) + " parent", quoted("link", parent) + " not found");
    if (model.links_.count(child) == 0)
      throw input_error(c.file, quoted("joint", name) + " child", quoted("link", child) + " not found");
    const auto [it, inserted] = parent_joint.emplace(child, joint.get());
    if (!inserted)
      throw input_error(c.file, quoted("link", child),
                        "is the child of two joints, '" + it->second->name + "' and '" + name + "'; expected a tree");
    tree.child_joints[parent].push_back(joint.get());
  }
  std::vector<std::string> roots;
  for (const auto& [name, link] : model.links_)
    if (parent_joint.count(name) == 0) roots.push_back(name);
  if (roots.size() > 1)
    throw input_error(c.file, "urdf",
                      "two roots, " + quoted("link", roots[0]) + " and " + quoted("link", roots[1]) +
                          " (an orphan link or a missing joint); expected one tree");
  if (roots.empty()) {
    if (model.links_.empty()) throw input_error(c.file, "urdf", "no links");
    throw input_error(c.file, "urdf",
                      "joints " + cycle_above(parent_joint, model.links_.begin()->first) +
                          " form a cycle; expected a tree with one root");
  }
  tree.root = roots[0];

  // Every link must hang from the root; one that does not sits on or below a cycle.
  std::set<std::string> reached = {tree.root};
  std::vector<std::string> stack = {tree.root};
  while (!stack.empty()) {
    const std::string link = stack.back();
    stack.pop_back();
    const auto it = tree.child_joints.find(link);
    if (it == tree.child_joints.end()) continue;
    for (const urdf::Joint* j : it->second)
      if (reached.insert(j->child_link_name).second) stack.push_back(j->child_link_name);
  }
  for (const auto& [name, link] : model.links_)
    if (reached.count(name) == 0)
      throw input_error(c.file, "urdf",
                        "joints " + cycle_above(parent_joint, name) + " form a cycle (" + quoted("link", name) +
                            " does not hang from root " + quoted("link", tree.root) + "); expected a tree");
  return tree;
}

}  // namespace

RobotDescription load_urdf(const std::filesystem::path& path) {
  Context c{path, path.string(), {}, {}};
  const std::string xml = read_regular_file(path, kMaxUrdfBytes, c.file, "urdf");
  XmlScan(c.file, xml, true).run();

  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedLog log;
    model = urdf::parseURDF(xml);
    const std::string messages = log.joined();
    if (!messages.empty()) throw input_error(c.file, "urdf", messages);
    if (!model) throw input_error(c.file, "urdf", "not a valid URDF");
  }
  const Tree tree = check_tree(c, *model);

  RobotDescription out;
  out.name = model->getName();
  out.source = std::filesystem::absolute(path);

  // Depth first from the root, children by name, so the order is deterministic;
  // an explicit stack, so a long chain cannot overflow the call stack.
  struct Pending {
    const urdf::Joint* joint;
    int parent_link;
  };
  std::vector<Pending> stack;
  auto add_link = [&](const std::string& name, int parent_joint) {
    LinkDescription ld = to_link(c, *model->links_.at(name));
    ld.parent_joint = parent_joint;
    const int link_index = static_cast<int>(out.links.size());
    out.links.push_back(std::move(ld));
    const auto it = tree.child_joints.find(name);
    if (it == tree.child_joints.end()) return;
    for (auto j = it->second.rbegin(); j != it->second.rend(); ++j) stack.push_back({*j, link_index});
  };
  add_link(tree.root, -1);
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    JointDescription jd = to_joint(c, *p.joint);
    jd.parent_link = p.parent_link;
    jd.child_link = static_cast<int>(out.links.size());
    const int joint_index = static_cast<int>(out.joints.size());
    out.joints.push_back(std::move(jd));
    add_link(p.joint->child_link_name, joint_index);
  }
  report_inertia(c);
  return out;
}

}  // namespace quadsim::sim
