// Hostile and broken URDFs: each class is refused with one InputError naming
// the file and the link, joint, attribute or value, and none crashes or hangs.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <random>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "sim/urdf.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// Published total masses, kg, and how closely the loader must reproduce them.
constexpr double kLaikagoMass_kg = 25.567;  // PyBullet's Laikago, and the project's copy
constexpr double kA1Mass_kg =
    4.713 + 4 * (0.696 + 1.013 + 0.166 + 0.06);  // trunk + 4 x (hip, thigh, calf, foot), a1.urdf
constexpr double kMassTolerance_kg = 1e-9;       // a sum of a few printed numbers
// Refusals must be quick: the old loader took ~26 s to crash on deep XML.
constexpr double kMaxRefusal_s = 5.0;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

// The message of the InputError that loading `file` throws; fails the test if none.
std::string refusal(const std::filesystem::path& file) {
  const auto start = std::chrono::steady_clock::now();
  try {
    sim::load_urdf(file);
  } catch (const InputError& e) {
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(elapsed_s < kMaxRefusal_s);
    return e.what();
  }
  FAIL("expected an InputError for " << file);
  return {};
}

// The project's Laikago with `from` (which must occur) replaced by `to`.
std::string laikago_with(const std::string& from, const std::string& to) {
  std::string urdf = read(test::source_dir() / "robots/laikago/laikago.urdf");
  const auto at = urdf.find(from);
  REQUIRE(at != std::string::npos);
  urdf.replace(at, from.size(), to);
  return urdf;
}

// The Laikago with `extra` inserted just before </robot>.
std::string laikago_plus(const std::string& extra) { return laikago_with("</robot>", extra + "</robot>"); }

const std::string kInertial =
    "<inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>";
std::string link(const std::string& name, const std::string& body = kInertial) {
  return "<link name='" + name + "'>" + body + "</link>";
}
std::string fixed(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name='" + name + "' type='fixed'><parent link='" + parent + "'/><child link='" + child + "'/></joint>";
}
std::string robot(const std::string& body) { return "<robot name='r'>" + body + "</robot>"; }

// A chain of n links, root 'l0', joined by fixed joints.
std::string fixed_chain(int n) {
  std::string body = link("l0");
  // Appends, not "l" + std::to_string(i): GCC 12 warns falsely (-Wrestrict) on that.
  auto numbered = [](char prefix, int i) {
    std::string s(1, prefix);
    s += std::to_string(i);
    return s;
  };
  for (int i = 1; i < n; ++i) {
    body += link(numbered('l', i), "");
    body += fixed(numbered('j', i), numbered('l', i - 1), numbered('l', i));
  }
  return robot(body);
}

// A link whose collision is the given mesh file.
std::string mesh_robot(const std::string& filename) {
  return robot(
      link("a", kInertial + "<collision><geometry><mesh filename='" + filename + "'/></geometry></collision>"));
}

}  // namespace

TEST_CASE("URDF tree: a self-loop or cycle or second parent or orphan is refused by name", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_tree");

  // The self-loop; the old recursive walk overflowed the stack.
  auto msg = refusal(
      write(dir, "self_loop.urdf",
            laikago_plus("<joint name='loop' type='fixed'><parent link='FR_toe'/><child link='FR_toe'/></joint>")));
  CHECK_THAT(msg, Catch::Contains("self_loop.urdf") && Catch::Contains("joint 'loop'") && Catch::Contains("FR_toe") &&
                      Catch::Contains("self-loop"));

  // A cycle beside the tree: urdfdom still finds one root.
  msg = refusal(
      write(dir, "cycle.urdf",
            robot(link("root") + link("x") + link("y") + fixed("x_to_y", "x", "y") + fixed("y_to_x", "y", "x"))));
  CHECK_THAT(msg, Catch::Contains("cycle.urdf") && Catch::Contains("'x_to_y'") && Catch::Contains("'y_to_x'") &&
                      Catch::Contains("cycle"));

  // A link with two parent joints.
  msg = refusal(write(dir, "two_parents.urdf",
                      robot(link("r") + link("a") + link("b") + fixed("r_a", "r", "a") + fixed("r_b", "r", "b") +
                            fixed("b_a", "b", "a"))));
  CHECK_THAT(msg, Catch::Contains("two_parents.urdf") && Catch::Contains("link 'a'") && Catch::Contains("'r_a'") &&
                      Catch::Contains("'b_a'"));

  // An orphan link is a second root.
  msg = refusal(write(dir, "orphan.urdf", laikago_plus(link("stray_link"))));
  CHECK_THAT(msg, Catch::Contains("orphan.urdf") && Catch::Contains("stray_link") && Catch::Contains("root"));
}

TEST_CASE("URDF tree: a long chain loads without recursion; past the link limit it is refused", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_chain");
  const auto d = sim::load_urdf(write(dir, "at_limit.urdf", fixed_chain(static_cast<int>(sim::kMaxUrdfLinks))));
  REQUIRE(d.links.size() == sim::kMaxUrdfLinks);
  for (std::size_t i = 1; i < d.links.size(); ++i)
    CHECK(d.joints[d.links[i].parent_joint].parent_link == static_cast<int>(i) - 1);

  auto msg = refusal(write(dir, "past_limit.urdf", fixed_chain(static_cast<int>(sim::kMaxUrdfLinks) + 1)));
  CHECK_THAT(msg, Catch::Contains("past_limit.urdf") && Catch::Contains("more than 1024 links"));
  // Long enough that the old recursive walk overflowed the stack.
  constexpr int kHugeChain = 100000;
  msg = refusal(write(dir, "huge_chain.urdf", fixed_chain(kHugeChain)));
  CHECK_THAT(msg, Catch::Contains("huge_chain.urdf") && Catch::Contains("more than 1024 links"));
}

TEST_CASE("URDF XML nesting is bounded before parsing", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_depth");
  auto nested = [](int levels) {  // robot + link + levels unknown elements, which urdfdom ignores
    std::string open, close;
    for (int i = 0; i < levels; ++i) {
      open += "<x>";
      close += "</x>";
    }
    return robot(link("a", kInertial + open + close));
  };
  const int allowed = sim::kMaxXmlDepth - 2;
  CHECK(sim::load_urdf(write(dir, "at_limit.urdf", nested(allowed))).links.size() == 1);
  auto msg = refusal(write(dir, "past_limit.urdf", nested(allowed + 1)));
  CHECK_THAT(msg, Catch::Contains("past_limit.urdf") && Catch::Contains("line 1") && Catch::Contains("nested deeper"));
  // The old loader crashed on this after about 26 s.
  constexpr int kHugeDepth = 200000;
  msg = refusal(write(dir, "deep.urdf", nested(kHugeDepth)));
  CHECK_THAT(msg, Catch::Contains("deep.urdf") && Catch::Contains("nested deeper"));
}

TEST_CASE("URDF and mesh files: only regular files within the size limit are read", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_files");
  const auto fifo = dir / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);

  // A FIFO, a directory, a device as the URDF: the old loader hung on the FIFO and /dev/zero.
  auto msg = refusal(fifo);
  CHECK_THAT(msg, Catch::Contains("fifo") && Catch::Contains("a FIFO; expected a regular file"));
  msg = refusal(dir);
  CHECK_THAT(msg, Catch::Contains("a directory; expected a regular file"));
  msg = refusal("/dev/zero");
  CHECK_THAT(msg, Catch::Contains("/dev/zero") && Catch::Contains("a device; expected a regular file"));

  // The same as a mesh, which physics and renderer would open later.
  msg = refusal(write(dir, "fifo_mesh.urdf", mesh_robot("fifo")));
  CHECK_THAT(msg, Catch::Contains("fifo_mesh.urdf") && Catch::Contains("link 'a' collision mesh 'fifo'") &&
                      Catch::Contains("a FIFO"));
  std::filesystem::create_directories(dir / "mesh_dir.obj");
  msg = refusal(write(dir, "dir_mesh.urdf", mesh_robot("mesh_dir.obj")));
  CHECK_THAT(msg, Catch::Contains("mesh 'mesh_dir.obj'") && Catch::Contains("a directory"));
  msg = refusal(write(dir, "dev_mesh.urdf", mesh_robot("/dev/zero")));
  CHECK_THAT(msg, Catch::Contains("mesh '/dev/zero'") && Catch::Contains("a device"));

  // Oversized: a URDF padded with a comment, a sparse mesh (no disk used).
  const std::string padding(sim::kMaxUrdfBytes, ' ');
  msg = refusal(write(dir, "big.urdf", laikago_plus("<!--" + padding + "-->")));
  CHECK_THAT(msg, Catch::Contains("big.urdf") && Catch::Contains("the limit is " + std::to_string(sim::kMaxUrdfBytes)));
  std::filesystem::remove(dir / "big.urdf");  // 16 MiB not worth keeping
  const auto big_mesh = dir / "big.stl";
  std::ofstream(big_mesh).close();
  std::filesystem::resize_file(big_mesh, sim::kMaxMeshBytes + 1);
  msg = refusal(write(dir, "big_mesh.urdf", mesh_robot("big.stl")));
  CHECK_THAT(
      msg, Catch::Contains("mesh 'big.stl'") && Catch::Contains("the limit is " + std::to_string(sim::kMaxMeshBytes)));

  // COLLADA meshes are XML: their nesting is bounded too.
  std::string dae = "<?xml version='1.0'?>";
  for (int i = 0; i < sim::kMaxXmlDepth + 1; ++i) dae += "<node>";
  write(dir, "deep.dae", dae);
  msg = refusal(write(dir, "deep_mesh.urdf", mesh_robot("deep.dae")));
  CHECK_THAT(msg, Catch::Contains("deep.dae") && Catch::Contains("nested deeper"));
}

TEST_CASE("URDF numbers: a malformed or non-finite value is refused naming link or joint and attribute and value",
          "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_numbers");
  struct Case {
    std::string from, to, where, value;  // replacement in laikago.urdf; what the message must name
  };
  const std::vector<Case> cases = {
      // The case: urdfdom dropped the link's mass, inertia and shapes and the robot weighed 11.852 kg.
      {"<mass value=\"13.715\"/>", "<mass value=\"13,715\"/>", "link 'chassis' inertial/mass value", "13,715"},
      {"<mass value=\"1.095\"/>", "<mass value=\"nan\"/>", "link 'FR_hip_motor' inertial/mass value", "nan"},
      {"ixx=\"0.001\"", "ixx=\"inf\"", "link 'FR_hip_motor' inertial/inertia ixx", "inf"},
      {"<origin xyz=\"0 0.02 0\"", "<origin xyz=\"0 abc 0\"", "link 'FR_hip_motor' inertial/origin xyz", "0 abc 0"},
      {"<box size=\"0.56 0.17 0.12\"/>", "<box size=\"0.56 0.17 -inf\"/>", "link 'chassis' visual/geometry/box size",
       "0.56 0.17 -inf"},
      {"<cylinder radius=\"0.045\"", "<cylinder radius=\"0.045m\"",
       "link 'FR_hip_motor' visual/geometry/cylinder radius", "0.045m"},
      {"rpy=\"0 0 0\"/>\n      <geometry><box", "rpy=\"0 nan 0\"/>\n      <geometry><box",
       "link 'chassis' visual/origin rpy", "0 nan 0"},
      {"<axis xyz=\"-1 0 0\"/>", "<axis xyz=\"-1 0\"/>", "joint 'FR_abduction' axis xyz", "-1 0"},
      {"effort=\"100.0\"", "effort=\"1e999\"", "joint 'FR_abduction' limit effort", "1e999"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    INFO(c.to);
    const std::string name = "bad_number_" + std::to_string(k) + ".urdf";
    const std::string msg = refusal(write(dir, name, laikago_with(c.from, c.to)));
    CHECK_THAT(msg, Catch::Contains(name) && Catch::Contains(c.where) && Catch::Contains("'" + c.value + "'"));
  }
  // A collision box (the first <box> is the chassis visual).
  const std::string urdf = read(test::source_dir() / "robots/laikago/laikago.urdf");
  const std::string box = "<box size=\"0.56 0.17 0.12\"/>";
  std::string bad = urdf;
  bad.replace(bad.find(box, bad.find("<collision>")), box.size(), "<box size=\"0.56 0.17 0,12\"/>");
  const std::string msg = refusal(write(dir, "bad_collision.urdf", bad));
  CHECK_THAT(msg, Catch::Contains("link 'chassis' collision/geometry/box size") && Catch::Contains("'0.56 0.17 0,12'"));
}

TEST_CASE("URDF: what urdfdom reports and carries on past is an error", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_urdfdom");
  // urdfdom logs "Mesh must contain a filename attribute" and keeps the link without its shapes.
  const auto msg = refusal(
      write(dir, "no_filename.urdf",
            laikago_with("<geometry><box size=\"0.56 0.17 0.12\"/></geometry>", "<geometry><mesh/></geometry>")));
  CHECK_THAT(msg, Catch::Contains("no_filename.urdf") && Catch::Contains("chassis"));
  // An inertial without a mass.
  const auto msg2 = refusal(write(dir, "no_mass.urdf", laikago_with("<mass value=\"13.715\"/>", "")));
  CHECK_THAT(msg2, Catch::Contains("no_mass.urdf") && Catch::Contains("chassis"));
}

TEST_CASE("URDF values: mass and inertia and axis and limits are checked", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_values");
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"<mass value=\"1.095\"/>", "<mass value=\"0\"/>",
       "link 'FR_hip_motor' inertial/mass value: value 0; expected a finite mass > 0 kg"},
      // Shortest round-trip form: the old "%g"-style message printed -0.3.
      {"<mass value=\"1.095\"/>", "<mass value=\"-0.30000000000000004\"/>", "value -0.30000000000000004;"},
      {"ixx=\"0.001\" ixy=\"0\"", "ixx=\"0.001\" ixy=\"0.01\"",
       "link 'FR_hip_motor' inertial/inertia: principal moments"},
      {"ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.002\"",
       "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.004\"", "triangle inequality"},
      {"ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.002\"",
       "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0\"", "expected a positive-definite tensor"},
      {"<axis xyz=\"-1 0 0\"/>", "<axis xyz=\"0 0 0\"/>", "joint 'FR_abduction'"},
      {"effort=\"100.0\"", "effort=\"-100\"", "joint 'FR_abduction' limit effort: value -100; expected >= 0"},
      {"lower=\"-0.873\" upper=\"1.0472\"", "lower=\"1.0472\" upper=\"-0.873\"", "lower 1.0472, upper -0.873"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    INFO(cases[k].to);
    const std::string name = "bad_value_" + std::to_string(k) + ".urdf";
    const std::string msg = refusal(write(dir, name, laikago_with(cases[k].from, cases[k].to)));
    CHECK_THAT(msg, Catch::Contains(name) && Catch::Contains(cases[k].expected));
  }
}

TEST_CASE("shipped URDFs still load with their published masses", "[urdf][hostile]") {
  const auto laikago = sim::load_urdf(test::source_dir() / "robots/laikago/laikago.urdf");
  CHECK(laikago.total_mass_kg() == Approx(kLaikagoMass_kg).margin(kMassTolerance_kg));
  // Links parents first, children by name (the order every index relies on).
  const std::vector<std::string> first = {"chassis",      "FL_hip_motor", "FL_upper_leg",
                                          "FL_lower_leg", "FL_toe",       "FR_hip_motor"};
  for (std::size_t i = 0; i < first.size(); ++i) CHECK(laikago.links[i].name == first[i]);

  const auto a1 = sim::load_urdf(test::source_dir() / "robots/a1/a1.urdf");
  CHECK(a1.total_mass_kg() == Approx(kA1Mass_kg).margin(kMassTolerance_kg));
  for (const char* leg : {"thesis_leg_isotropic.urdf", "thesis_leg_rod.urdf"})  // the rod has one zero moment
    CHECK_NOTHROW(sim::load_urdf(test::source_dir() / "robots/thesis_leg" / leg));

  const auto pybullet = test::require_shared("robots/laikago-pybullet/laikago_toes_zup.urdf");
  CHECK(sim::load_urdf(pybullet).total_mass_kg() == Approx(kLaikagoMass_kg).margin(kMassTolerance_kg));
  CHECK_NOTHROW(sim::load_urdf(pybullet.parent_path() / "laikago_toes_zup_lores.urdf"));
  // These three give the 13.715 kg chassis a zero inertia tensor (the old loader took it), and
  // every leg link too: all 13 are named, in one message.
  for (const char* variant : {"laikago.urdf", "laikago_toes.urdf", "laikago_toes_limits.urdf"}) {
    INFO(variant);
    CHECK_THAT(refusal(pybullet.parent_path() / variant),
               Catch::Contains("inertial/inertia of 13 links") && Catch::Contains("'chassis' (0, 0, 0)") &&
                   Catch::Contains("'RR_lower_leg' (0, 0, 0)") && Catch::Contains("positive-definite"));
  }
}

// A cheap stand-in for a fuzzer: seeded mutations of the Laikago URDF either
// load or throw InputError; nothing else escapes (a crash fails the run).
TEST_CASE("URDF mutations load or throw InputError and nothing else", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_mutations");
  const std::string original = read(test::source_dir() / "robots/laikago/laikago.urdf");
  constexpr int kMutations = 2000;  // a few seconds; seeded, so every run tries the same files
  constexpr std::string_view kAlphabet = "<>/=\"' \n-.,e0123456789naifx";
  std::mt19937 rng(13);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  int loaded = 0, refused = 0;
  for (int k = 0; k < kMutations; ++k) {
    std::string urdf = original;
    const int edits = 1 + static_cast<int>(pick(3));
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = pick(urdf.size());
      switch (pick(4)) {
        case 0: urdf[at] = kAlphabet[pick(kAlphabet.size())]; break;                 // replace a byte
        case 1: urdf.insert(at, 1, kAlphabet[pick(kAlphabet.size())]); break;       // insert a byte
        case 2: urdf.erase(at, 1 + pick(40)); break;                                 // delete a range
        default: urdf.insert(at, urdf.substr(pick(urdf.size()), 1 + pick(200)));   // duplicate a range
      }
    }
    const auto file = write(dir, "mutant.urdf", urdf);
    try {
      sim::load_urdf(file);
      ++loaded;
    } catch (const InputError&) {
      ++refused;
    } catch (const std::exception& e) {
      write(dir, "escaped_" + std::to_string(k) + ".urdf", urdf);
      FAIL("mutation " << k << " threw a non-InputError: " << e.what());
    }
  }
  INFO("loaded " << loaded << ", refused " << refused);
  CHECK(refused > 0);
}

// Issue 22.4: urdfdom logs an undefined material twice; the message named the link twice.
TEST_CASE("URDF: an undefined material is named once, with the accepted form", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_material");
  const std::string msg = refusal(write(dir, "material.urdf", laikago_with("<material name=\"body\"/>", "<material name=\"nope\"/>")));
  CHECK_THAT(msg, Catch::Contains("material.urdf") && Catch::Contains("material 'nope'") && Catch::Contains("<color rgba="));
  std::size_t named = 0;
  for (std::size_t at = msg.find("material 'nope'"); at != std::string::npos; at = msg.find("material 'nope'", at + 1)) ++named;
  CHECK(named == 1);
}

// Issue 22.4: a generator's slip shows in every link; one message names them all.
TEST_CASE("URDF: every link whose inertia fails the triangle inequality is named, in one line", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_triangle");
  std::string urdf = read(test::source_dir() / "robots/laikago/laikago.urdf");
  const std::string hip = "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.002\"";
  const std::string bad = "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.004\"";
  int replaced = 0;
  for (auto at = urdf.find(hip); at != std::string::npos; at = urdf.find(hip, at + bad.size()), ++replaced)
    urdf.replace(at, hip.size(), bad);
  REQUIRE(replaced == 4);  // the four hip motors
  const std::string msg = refusal(write(dir, "triangle.urdf", urdf));
  CHECK_THAT(msg, Catch::Contains("triangle.urdf: inertial/inertia of 4 links: ") && Catch::Contains("triangle inequality"));
  for (const char* link : {"'FL_hip_motor'", "'FR_hip_motor'", "'RL_hip_motor'", "'RR_hip_motor'"}) CHECK_THAT(msg, Catch::Contains(link));
  CHECK(msg.find('\n') == std::string::npos);
}

// Issue 22.15: a visual mesh that is a file but no mesh passed the load and failed after the run.
TEST_CASE("URDF: a mesh file that assimp cannot read as triangles is refused at load", "[urdf][hostile]") {
  const auto dir = test::scratch_dir("urdf_hostile_not_a_mesh");
  write(dir, "notes.stl", "these are my notes, not a mesh\n");
  const std::string box = "<box size=\"0.56 0.17 0.12\"/>";  // the chassis visual
  const std::string msg = refusal(write(dir, "not_a_mesh.urdf", laikago_with(box, "<mesh filename=\"notes.stl\"/>")));
  CHECK_THAT(msg, Catch::StartsWith((dir / "not_a_mesh.urdf").string() + ": link 'chassis' visual mesh 'notes.stl': ") &&
                      Catch::Contains("expected a mesh file with triangles"));
  // A real mesh of the same shape loads (an ASCII STL tetrahedron).
  write(dir, "tetra.stl",
        "solid t\n"
        "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 0.1 0\nvertex 0.1 0 0\nendloop\nendfacet\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0 0.1\nendloop\nendfacet\n"
        "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.1\nvertex 0 0.1 0\nendloop\nendfacet\n"
        "facet normal 1 1 1\nouter loop\nvertex 0.1 0 0\nvertex 0 0.1 0\nvertex 0 0 0.1\nendloop\nendfacet\n"
        "endsolid t\n");
  CHECK_NOTHROW(sim::load_urdf(write(dir, "mesh.urdf", laikago_with(box, "<mesh filename=\"tetra.stl\"/>"))));
}
