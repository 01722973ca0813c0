// The Python module quadsim._quadsim: quadsim::Simulation (include/quadsim/)
// for Python, as MuJoCo's and pybind11's own bindings do it: numpy arrays for
// the state, Python callables as controllers and observers, the GIL released
// while C++ steps, Ctrl-C and a callable's exception ending a step() at once.
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "app/cli/cli.h"
#include "quadsim/simulation.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using quadsim::MotionCommand;
using quadsim::State;
using quadsim::SwingReference;
using quadsim::Vector12;
using quadsim::Vector3;

// Steps between two looks at Python's pending signals (Ctrl-C): 20 ms of
// simulated time, a few ms of CPU, and no measurable cost per step.
constexpr long kSignalCheckSteps = 20;

// ---- Values ---------------------------------------------------------------

py::object to_python(const quadsim::Value& value) {
  return std::visit(
      [](const auto& v) -> py::object {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>) {
          return py::none();
        } else if constexpr (std::is_same_v<T, quadsim::Value::Array>) {
          py::list list;
          for (const quadsim::Value& e : v) list.append(to_python(e));
          return list;
        } else if constexpr (std::is_same_v<T, quadsim::Value::Object>) {
          py::dict dict;
          for (const auto& [k, e] : v) dict[py::str(k)] = to_python(e);
          return dict;
        } else {
          return py::cast(v);
        }
      },
      value.data());
}

// A Python value as the YAML text `--set key=value` takes.
std::string yaml_text(py::handle value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) {
    const double x = value.cast<double>();
    if (std::isnan(x)) return ".nan";
    if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
    return py::repr(value).cast<std::string>();  // the shortest text that reads back to the same double
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    std::string out = "{";
    for (const auto& [k, v] : value.cast<py::dict>())
      out += (out.size() > 1 ? ", " : "") + py::str(k).cast<std::string>() + ": " + yaml_text(v);
    return out + "}";
  }
  if (py::isinstance<py::sequence>(value)) {
    std::string out = "[";
    for (py::handle e : value.cast<py::sequence>()) out += (out.size() > 1 ? ", " : "") + yaml_text(e);
    return out + "]";
  }
  // numpy scalars and the like: their str() is their number.
  return py::str(value).cast<std::string>();
}

// `set`: a dict {key: value} or a list of "key=value" strings, as --set takes them.
std::vector<std::string> overrides(const py::object& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::dict>(set)) {
    for (const auto& [k, v] : set.cast<py::dict>()) out.push_back(py::str(k).cast<std::string>() + "=" + yaml_text(v));
    return out;
  }
  if (py::isinstance<py::str>(set))
    throw py::type_error("set: expected a dict {key: value} or a list of 'key=value' strings, got a str");
  for (py::handle e : set.cast<py::sequence>()) {
    if (!py::isinstance<py::str>(e)) throw py::type_error("set: every item of a list must be a 'key=value' string");
    out.push_back(e.cast<std::string>());
  }
  return out;
}

// ---- The simulation and its Python parts -----------------------------------

class PySimulation;

// A Python exception raised inside a callable the C++ loop called: kept here,
// the simulation interrupted, and raised again when step()/run_until() returns.
void keep_error(PySimulation* owner, py::error_already_set&& error);

Vector12 torques_of(const py::object& out, const char* who) {
  Vector12 tau;
  try {
    tau = out.cast<Vector12>();
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(who) + " returned " + py::repr(out).cast<std::string>() +
                          "; expected 12 joint torques (N m), FR FL RR RL x abduction hip knee");
  }
  for (int j = 0; j < quadsim::kJointCount; ++j)
    if (!std::isfinite(tau[j]))
      throw py::value_error(std::string(who) + " returned a non-finite torque at joint " + std::to_string(j));
  return tau;
}

// A Python callable called from the loop: with the GIL, and an exception it
// raises kept for the caller of step()/run_until() (the simulation stops at
// once); the loop then gets `fallback`.
class PyCallback {
 public:
  PyCallback(py::object f, PySimulation* owner) : f_(std::move(f)), owner_(owner) {}
  ~PyCallback() {
    py::gil_scoped_acquire gil;
    f_ = py::object();
  }

 protected:
  template <class T, class Call>
  T call(T fallback, Call&& body) {
    py::gil_scoped_acquire gil;
    try {
      return body(f_);
    } catch (py::error_already_set& e) {
      keep_error(owner_, std::move(e));
    } catch (const py::builtin_exception& e) {
      e.set_error();
      keep_error(owner_, py::error_already_set());
    }
    return fallback;
  }

 private:
  py::object f_;
  PySimulation* owner_;
};

// The callable returns 12 torques or a quadsim.JointCommand (PD targets and torques).
class PyController final : public quadsim::Controller, PyCallback {
 public:
  using PyCallback::PyCallback;
  Vector12 compute(const State& state, const MotionCommand& motion) override { return command(state, motion).tau_ff; }
  quadsim::JointCommand command(const State& state, const MotionCommand& motion) override {
    return call(quadsim::JointCommand{}, [&](py::object& f) {
      const py::object out = f(state, motion);
      if (py::isinstance<quadsim::JointCommand>(out)) return out.cast<quadsim::JointCommand>();
      quadsim::JointCommand c;
      c.tau_ff = torques_of(out, "controller");
      return c;
    });
  }
};

class PySwingController final : public quadsim::SwingController, PyCallback {
 public:
  using PyCallback::PyCallback;
  Vector3 compute(int leg, double phase, const SwingReference& reference, const State& state) override {
    return call(Vector3(Vector3::Zero()), [&](py::object& f) {
      const py::object out = f(leg, phase, reference, state);
      Vector3 tau;
      try {
        tau = out.cast<Vector3>();
      } catch (const py::cast_error&) {
        throw py::value_error("swing_controller returned " + py::repr(out).cast<std::string>() +
                              "; expected the leg's 3 joint torques (N m): abduction, hip, knee");
      }
      if (!tau.allFinite()) throw py::value_error("swing_controller returned a non-finite torque for leg " + std::to_string(leg));
      return tau;
    });
  }
};

class PyObserver final : public quadsim::Observer, PyCallback {
 public:
  using PyCallback::PyCallback;
  bool on_step(const State& truth, const MotionCommand& command) override {
    return call(false, [&](py::object& f) { return static_cast<bool>(py::bool_(f(truth, command))); });
  }
};

class PySimulation {
 public:
  // Builds through `make` (a config file or YAML text) with the Python callables in place.
  template <class Make>
  PySimulation(Make make, const py::object& set, const py::object& out, bool progress, const py::object& controller,
               const py::object& swing_controller) {
    quadsim::SimulationOptions options;
    options.set = overrides(set);
    if (!out.is_none()) options.out = out.cast<std::filesystem::path>();
    options.progress = progress;
    if (!controller.is_none()) {
      if (!PyCallable_Check(controller.ptr())) throw py::type_error("controller: expected a callable f(state, command)");
      options.controller = std::make_shared<PyController>(controller, this);
    }
    if (!swing_controller.is_none()) {
      if (!PyCallable_Check(swing_controller.ptr()))
        throw py::type_error("swing_controller: expected a callable f(leg, phase, reference, state)");
      options.swing_controller = std::make_shared<PySwingController>(swing_controller, this);
    }
    sim_ = std::make_unique<quadsim::Simulation>(make(std::move(options)));
    sim_->robot();  // built now, so that reading it while stepping only reads
  }
  ~PySimulation() { sim_.reset(); }

  quadsim::Simulation& sim() { return *sim_; }

  bool step(long n) {
    if (n < 0) throw py::value_error("step: n = " + std::to_string(n) + ", expected a number of steps >= 0");
    Busy busy(*this);
    long done = 0;
    bool going = !sim_->stop_reason();
    while (going && done < n) {
      const long chunk = std::min(n - done, kSignalCheckSteps);
      {
        py::gil_scoped_release release;
        going = sim_->step(chunk);
      }
      done += chunk;
      after_chunk();
    }
    return going && !sim_->stop_reason();
  }

  bool run_until(double t_s) {
    if (!std::isfinite(t_s)) throw py::value_error("run_until: t = " + std::to_string(t_s) + " s, expected a finite time");
    Busy busy(*this);
    const double chunk_s = kSignalCheckSteps * sim_->timestep();
    bool going = !sim_->stop_reason();
    // Chunks end no later than t_s, so the steps taken are run_until(t_s)'s own.
    while (going && sim_->time() < t_s - 0.5 * sim_->timestep()) {
      const double until = std::min(t_s, sim_->time() + chunk_s);
      {
        py::gil_scoped_release release;
        going = sim_->run_until(until);
      }
      after_chunk();
    }
    return going && !sim_->stop_reason();
  }

  py::object finish() {
    Busy busy(*this);
    quadsim::Value summary;
    {
      py::gil_scoped_release release;
      summary = sim_->finish();
    }
    return to_python(summary);
  }

  py::object run() {
    run_until(sim_->duration());
    return finish();
  }

  void set_command(const py::object& vx, const py::object& vy, const py::object& wz, const py::object& body_height,
                   const py::object& pitch, const py::object& gait) {
    Busy busy(*this);
    MotionCommand c = sim_->command();
    if (!vx.is_none()) c.vx = vx.cast<double>();
    if (!vy.is_none()) c.vy = vy.cast<double>();
    if (!wz.is_none()) c.wz = wz.cast<double>();
    if (!body_height.is_none()) c.body_height = body_height.cast<double>();
    if (!pitch.is_none()) c.body_pitch = pitch.cast<double>();
    if (!gait.is_none()) c.gait = gait.cast<std::string>();
    sim_->set_command(c);
  }

  // Everything but interrupt() and the robot's model is refused while another
  // thread (or a controller called by this one) is stepping this simulation.
  void check_idle(const char* what) {
    if (busy_) throw std::runtime_error(std::string("quadsim.Simulation.") + what + ": the simulation is stepping (in another thread, or this is called from its controller or observer)");
  }

  void add_observer(const py::object& f) {
    Busy busy(*this);
    if (!PyCallable_Check(f.ptr())) throw py::type_error("add_observer: expected a callable f(state, command)");
    sim_->add_observer(std::make_shared<PyObserver>(f, this));
  }

  void reset(unsigned seed) {
    Busy busy(*this);
    error_.reset();
    sim_->reset(seed);
    sim_->robot();
  }

  void keep(py::error_already_set&& error) {
    if (!error_) error_.emplace(std::move(error));
    sim_->interrupt();
  }

 private:
  struct Busy {
    explicit Busy(PySimulation& s) : s_(s) {
      if (s_.busy_.exchange(true))
        throw std::runtime_error("quadsim.Simulation: the simulation is stepping (in another thread, or this is called "
                                 "from its controller or observer)");
    }
    ~Busy() { s_.busy_ = false; }
    PySimulation& s_;
  };

  // A callable's exception first, then a pending signal (Ctrl-C: KeyboardInterrupt).
  void after_chunk() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
    if (PyErr_CheckSignals() != 0) {
      py::error_already_set e;
      // Stopped as a stop signal stops the command line's run: at the next step, marked interrupted.
      sim_->interrupt();
      {
        py::gil_scoped_release release;
        sim_->step(1);
      }
      throw e;
    }
  }

  std::unique_ptr<quadsim::Simulation> sim_;
  std::optional<py::error_already_set> error_;
  std::atomic<bool> busy_{false};
};

void keep_error(PySimulation* owner, py::error_already_set&& error) { owner->keep(std::move(error)); }

// sim.robot and its legs: views of the simulation's model (a reset() rebuilds
// it), so they hold the simulation, not the model.
struct PyRobot {
  std::shared_ptr<PySimulation> owner;
  const quadsim::Robot& robot() const { return owner->sim().robot(); }
};

struct PyLeg {
  std::shared_ptr<PySimulation> owner;
  int index = 0;
  const quadsim::RobotLeg& leg() const { return owner->sim().robot().legs[static_cast<std::size_t>(index)]; }
};

// ---- State fields as numpy views ---------------------------------------------

// An Eigen member as a writable numpy view into its object (s.q[3] = 0.1 writes
// the state), assignable from any array-like of its shape.
template <class T, class M, class... Extra>
void eigen_field(py::class_<T, Extra...>& c, const char* name, M T::*member, const char* doc) {
  c.def_property(
      name, py::cpp_function([member](T& self) -> M& { return self.*member; }, py::return_value_policy::reference_internal),
      [member, name](T& self, const py::object& value) {
        try {
          self.*member = value.cast<M>();
        } catch (const py::cast_error&) {
          throw py::value_error(std::string(name) + ": expected an array of shape (" + std::to_string(M::RowsAtCompileTime) +
                                (M::ColsAtCompileTime > 1 ? ", " + std::to_string(M::ColsAtCompileTime) : std::string(",")) +
                                "), got " + py::repr(value).cast<std::string>());
        }
      },
      doc);
}

// A State or a reference built from keyword arguments (State(t=1.0, q=...)).
template <class T>
T from_kwargs(const py::kwargs& kwargs, const char* type_name) {
  T value{};
  py::object view = py::cast(&value, py::return_value_policy::reference);
  for (const auto& [k, v] : kwargs) {
    const std::string key = py::str(k);
    if (!py::hasattr(view, k) || key.starts_with("_"))
      throw py::type_error(std::string(type_name) + "() got an unexpected keyword argument '" + key + "'");
    py::setattr(view, k, v);
  }
  return value;
}

std::string state_repr(const State& s) {
  const auto fmt = [](double x) { return py::repr(py::float_(x)).cast<std::string>(); };
  return "quadsim.State(t=" + fmt(s.t) + ", base_position=[" + fmt(s.base_position.x()) + ", " + fmt(s.base_position.y()) +
         ", " + fmt(s.base_position.z()) + "], ...)";
}

}  // namespace

PYBIND11_MODULE(_quadsim, m) {
  m.doc() = "quadsim: a steppable quadruped simulation (Bullet, 1 kHz) with the command line's checks and outputs.";

  // Bad input: a ValueError carrying the command line's one-line message.
  py::register_exception<quadsim::InputError>(m, "InputError", PyExc_ValueError);
  m.attr("InputError").attr("__doc__") =
      "Bad input (a file, key or value): a ValueError whose message is the one line `quadsim` prints after "
      "'quadsim: error: '.";

  m.attr("LEG_COUNT") = quadsim::kLegCount;
  m.attr("JOINT_COUNT") = quadsim::kJointCount;

  py::class_<State> state(m, "State",
                          "The robot at one instant (world frame, Z up, SI units). Arrays are numpy views into this "
                          "object: s.q[3] = 0.1 changes it. Legs FR FL RR RL; joint j of leg l is q[3*l + j] "
                          "(abduction, hip, knee). Build one with State(t=..., q=..., ...) or take sim.state.");
  state.def(py::init([](const py::kwargs& kwargs) { return from_kwargs<State>(kwargs, "State"); }),
            "State(**fields): a state at rest at the origin, with the given fields set.");
  state.def_readwrite("t", &State::t, "Simulated time, s.");
  eigen_field(state, "base_position", &State::base_position, "Base link origin, m, (3,).");
  eigen_field(state, "base_quaternion", &State::base_quaternion, "Base to world rotation, (4,) w x y z.");
  eigen_field(state, "base_velocity", &State::base_velocity, "Velocity of the base origin, m/s, (3,).");
  eigen_field(state, "base_angular_velocity", &State::base_angular_velocity, "Base angular velocity, rad/s, world axes, (3,).");
  eigen_field(state, "q", &State::q, "Joint angles, rad, (12,).");
  eigen_field(state, "qd", &State::qd, "Joint rates, rad/s, (12,).");
  eigen_field(state, "tau", &State::tau, "Torques applied over the last step, N m, (12,). Ignored by set_state.");
  eigen_field(state, "foot_forces", &State::foot_forces, "Ground force on each foot, N, (4, 3). Ignored by set_state.");
  eigen_field(state, "foot_positions", &State::foot_positions, "Foot (toe sphere) centres, m, (4, 3). Ignored by set_state.");
  state.def_property(
      "contacts",
      [](py::object self) {
        State& s = self.cast<State&>();
        return py::array(py::dtype::of<bool>(), {quadsim::kLegCount}, {sizeof(bool)}, s.contacts.data(), self);
      },
      [](State& s, const py::array_t<bool, py::array::forcecast>& value) {
        if (value.ndim() != 1 || value.shape(0) != quadsim::kLegCount)
          throw py::value_error("contacts: expected 4 booleans (FR FL RR RL)");
        for (int l = 0; l < quadsim::kLegCount; ++l) s.contacts[static_cast<std::size_t>(l)] = value.at(l);
      },
      "Whether each foot touches the ground, (4,) bool. Ignored by set_state.");
  state.def("copy", [](const State& s) { return s; }, "An independent copy.");
  state.def("__copy__", [](const State& s) { return s; });
  state.def("__deepcopy__", [](const State& s, py::dict) { return s; }, "memo"_a);
  state.def("__repr__", &state_repr);

  py::class_<quadsim::JointCommand> joint_command(
      m, "JointCommand",
      "The hybrid command of the Unitree SDKs, which a controller may return instead of 12 torques: per joint "
      "(FR FL RR RL x abduction hip knee) the motor's low-level loop applies tau_ff + kp (q_des - q) + kd (qd_des - qd) "
      "at the joint's own angle and rate, at the rate of the scenario's actuators section. All zero by default.");
  joint_command.def(py::init([](const py::kwargs& kwargs) { return from_kwargs<quadsim::JointCommand>(kwargs, "JointCommand"); }),
                    "JointCommand(**fields): all zero but the fields given, e.g. JointCommand(q_des=q, kp=kp, kd=kd).");
  eigen_field(joint_command, "q_des", &quadsim::JointCommand::q_des, "Position targets, rad, (12,).");
  eigen_field(joint_command, "qd_des", &quadsim::JointCommand::qd_des, "Rate targets, rad/s, (12,).");
  eigen_field(joint_command, "kp", &quadsim::JointCommand::kp, "Position gains, N m/rad, >= 0, (12,).");
  eigen_field(joint_command, "kd", &quadsim::JointCommand::kd, "Rate gains, N m s/rad, >= 0, (12,).");
  eigen_field(joint_command, "tau_ff", &quadsim::JointCommand::tau_ff, "Feed-forward torques, N m, (12,).");

  py::class_<MotionCommand>(m, "MotionCommand",
                            "What the robot is told: a velocity in its heading frame (the world turned by the base's "
                            "yaw), a posture and a gait.")
      .def(py::init<>(), "A zero command (stand still, no gait).")
      .def_readwrite("vx", &MotionCommand::vx, "Forward velocity, m/s.")
      .def_readwrite("vy", &MotionCommand::vy, "Leftward velocity, m/s.")
      .def_readwrite("wz", &MotionCommand::wz, "Yaw rate, rad/s.")
      .def_readwrite("body_height", &MotionCommand::body_height, "Base origin above the ground under it, m.")
      .def_readwrite("body_pitch", &MotionCommand::body_pitch, "Z-Y-X pitch, positive nose down, rad.")
      .def_readwrite("gait", &MotionCommand::gait, "The gait's name (its file's stem, e.g. 'trot'); '' in a stand.")
      .def("__repr__", [](const MotionCommand& c) {
        return "quadsim.MotionCommand(vx=" + py::repr(py::float_(c.vx)).cast<std::string>() +
               ", vy=" + py::repr(py::float_(c.vy)).cast<std::string>() + ", wz=" + py::repr(py::float_(c.wz)).cast<std::string>() +
               ", body_height=" + py::repr(py::float_(c.body_height)).cast<std::string>() +
               ", body_pitch=" + py::repr(py::float_(c.body_pitch)).cast<std::string>() + ", gait=" +
               py::repr(py::str(c.gait)).cast<std::string>() + ")";
      });

  py::class_<SwingReference> ref(m, "SwingReference",
                                 "Where a swing foot should be now, from the built-in swing trajectory: given to a "
                                 "swing_controller. Position, velocity and acceleration are of the foot relative to the "
                                 "moving hip, in hip-frame axes; q, qd, qdd the same motion in joint space.");
  ref.def(py::init([](const py::kwargs& kwargs) { return from_kwargs<SwingReference>(kwargs, "SwingReference"); }),
          "SwingReference(**fields): all zero but the fields given.");
  eigen_field(ref, "position", &SwingReference::position, "Foot relative to the hip, hip axes, m, (3,).");
  eigen_field(ref, "velocity", &SwingReference::velocity, "Foot velocity relative to the moving hip frame, m/s, (3,).");
  eigen_field(ref, "acceleration", &SwingReference::acceleration, "Foot acceleration, hip axes, m/s^2, (3,).");
  eigen_field(ref, "q", &SwingReference::q, "The leg's joint angles on the reference, rad, (3,).");
  eigen_field(ref, "qd", &SwingReference::qd, "Joint rates, rad/s, (3,).");
  eigen_field(ref, "qdd", &SwingReference::qdd, "Joint accelerations, rad/s^2, (3,).");
  eigen_field(ref, "foot_position_world", &SwingReference::foot_position_world, "The reference in world, m, (3,).");
  eigen_field(ref, "foothold_world", &SwingReference::foothold_world, "Where the swing ends, world, m, (3,).");
  eigen_field(ref, "gravity_hip", &SwingReference::gravity_hip, "Gravity in hip-frame axes, m/s^2, (3,).");

  py::class_<PyLeg>(m, "RobotLeg",
                    "One leg's exact model (the built-in controllers'), in its hip frame (body axes, origin at the "
                    "abduction joint); q, qd are the leg's 3 joint angles and rates (abduction, hip, knee).")
      .def("foot_position", [](const PyLeg& l, const Vector3& q) { return l.leg().foot_position(q); }, "q"_a,
           "Foot (toe sphere centre) position in the hip frame, m, (3,).")
      .def("jacobian", [](const PyLeg& l, const Vector3& q) { return l.leg().jacobian(q); }, "q"_a,
           "d foot_position / d q, (3, 3): the foot's hip-frame velocity is jacobian(q) @ qd.")
      .def("mass_matrix", [](const PyLeg& l, const Vector3& q) { return l.leg().mass_matrix(q); }, "q"_a,
           "Joint-space mass matrix M(q), kg m^2, (3, 3).")
      .def("coriolis", [](const PyLeg& l, const Vector3& q, const Vector3& qd) { return l.leg().coriolis(q, qd); }, "q"_a,
           "qd"_a, "Coriolis and centrifugal matrix C(q, qd), (3, 3): the torques are C @ qd, N m.")
      .def("gravity", [](const PyLeg& l, const Vector3& q, const Vector3& g) { return l.leg().gravity(q, g); }, "q"_a,
           "g"_a = Vector3(0.0, 0.0, -9.81),
           "Joint torques that hold the leg against gravity g (hip-frame axes; a swing reference's gravity_hip), N m, (3,).")
      .def("hip_position", [](const PyLeg& l) { return l.leg().hip_position(); },
           "The abduction joint's position in the base frame, m, (3,).")
      .def_property_readonly("name", [](const PyLeg& l) { return l.owner->sim().robot().leg_names[static_cast<std::size_t>(l.index)]; },
                             "The leg's name: FR, FL, RR or RL.")
      .def("__repr__", [](const PyLeg& l) { return "<quadsim.RobotLeg " + l.owner->sim().robot().leg_names[static_cast<std::size_t>(l.index)] + ">"; });

  py::class_<PyRobot>(m, "Robot", "The simulated robot's model: names, limits, mass and each leg's exact kinematics and dynamics.")
      .def_property_readonly("name", [](const PyRobot& r) { return r.robot().name; }, "The robot YAML's stem, e.g. 'laikago'.")
      .def_property_readonly("leg_names", [](const PyRobot& r) { return r.robot().leg_names; }, "FR, FL, RR, RL.")
      .def_property_readonly("joint_names", [](const PyRobot& r) { return r.robot().joint_names; }, "The URDF's joints in state order (12).")
      .def_property_readonly("foot_names", [](const PyRobot& r) { return r.robot().foot_names; }, "The URDF links of the feet (4).")
      .def_property_readonly("q_min", [](const PyRobot& r) { return r.robot().q_min; }, "Joint position lower limits, rad, (12,).")
      .def_property_readonly("q_max", [](const PyRobot& r) { return r.robot().q_max; }, "Joint position upper limits, rad, (12,).")
      .def_property_readonly("torque_limit", [](const PyRobot& r) { return r.robot().torque_limit; }, "Joint torque limits, N m, (12,).")
      .def_property_readonly("standing_q", [](const PyRobot& r) { return r.robot().standing_q; }, "The standing pose, rad, (12,).")
      .def_property_readonly("total_mass", [](const PyRobot& r) { return r.robot().total_mass; }, "Mass of all links, kg.")
      .def_property_readonly(
          "legs",
          [](const PyRobot& r) {
            std::vector<PyLeg> legs;
            for (int l = 0; l < quadsim::kLegCount; ++l) legs.push_back(PyLeg{r.owner, l});
            return legs;
          },
          "The four legs' models (quadsim.RobotLeg), FR FL RR RL.")
      .def("__repr__", [](const PyRobot& r) { return "<quadsim.Robot " + r.robot().name + ">"; });

  py::class_<PySimulation, std::shared_ptr<PySimulation>> simulation(m, "Simulation", R"doc(
A scenario config built, stepped, read and commanded from Python (quadsim::Simulation).

    sim = quadsim.Simulation("configs/trot.yaml", set={"duration_s": 3})
    sim.step(500)                       # 0.5 s at 1 kHz
    sim.set_command(vx=0.8, wz=0.3)     # replaces the config's command schedule from now on
    sim.run_until(3.0)
    summary = sim.finish()              # the figures of summary.json, as a dict

Built exactly as `quadsim run` builds it: every check, the same one-line errors (ValueError,
quadsim.InputError). With `out` it writes what `quadsim run` writes (config.resolved.yaml and
log.csv as it steps, summary.json, plots and report.html on finish()); without, nothing.
The GIL is released while it steps; Ctrl-C stops a step()/run_until() (the simulation is then
stopped, interrupted, and KeyboardInterrupt raised), and so does an exception raised by a Python
controller or observer (raised again from step()/run_until()).
)doc");
  simulation.def(py::init([](const std::filesystem::path& config, const py::object& set, const py::object& out, bool progress,
                             const py::object& controller, const py::object& swing_controller) {
                   return std::make_shared<PySimulation>(
                       [&](quadsim::SimulationOptions o) { return quadsim::Simulation(config, std::move(o)); }, set, out,
                       progress, controller, swing_controller);
                 }),
                 "config"_a, "set"_a = py::none(), "out"_a = py::none(), "progress"_a = false, "controller"_a = py::none(),
                 "swing_controller"_a = py::none(), R"doc(
config: a scenario YAML's path (relative paths in it are relative to the file).
set: overrides as `quadsim run --set` takes them: a dict {"duration_s": 3, "locomotion.plots": False}
     or a list of "key.path=value" strings.
out: an output directory (written as `quadsim run --out` writes it), or None: nothing is written.
progress: the progress line on stderr.
controller: f(state, command) -> 12 joint torques (any array-like) or a quadsim.JointCommand
     (PD targets and torques for the motors' low-level loop), called at every physics step
     in place of the scenario's built-in controller.
swing_controller: f(leg, phase, reference, state) -> that leg's 3 torques, called for each leg
     in swing in place of the locomotion controller's swing law (locomotion scenarios only);
     leg 0..3 (FR FL RR RL), phase 0 at lift-off to 1 at touch-down, reference a SwingReference.
Raises ValueError (quadsim.InputError) with the command line's message for any bad input.)doc");
  simulation.def_static(
      "from_yaml",
      [](const std::string& text, const std::filesystem::path& base_dir, const py::object& set, const py::object& out,
         bool progress, const py::object& controller, const py::object& swing_controller) {
        return std::make_shared<PySimulation>(
            [&](quadsim::SimulationOptions o) { return quadsim::Simulation::from_yaml(text, base_dir, std::move(o)); }, set,
            out, progress, controller, swing_controller);
      },
      "text"_a, "base_dir"_a, "set"_a = py::none(), "out"_a = py::none(), "progress"_a = false, "controller"_a = py::none(),
      "swing_controller"_a = py::none(),
      "A Simulation from a scenario's YAML text; relative paths in it are relative to base_dir. Other arguments as "
      "Simulation().");
  simulation.def("step", &PySimulation::step, "n"_a = 1,
                 "Takes up to n physics steps (fewer if the simulation stops: see stop_reason). Returns whether it can "
                 "go on.");
  simulation.def("run_until", &PySimulation::run_until, "t"_a,
                 "Steps until time >= t (to the physics step) or the simulation stops. Returns whether it can go on.");
  simulation.def("run", &PySimulation::run, "Steps to the config's duration_s, then finish(): returns the summary dict.");
  simulation.def("finish", &PySimulation::finish,
                 "Writes an out directory's remaining outputs (summary.json, plots, report.html) and returns the summary "
                 "dict; no step after it. Later calls return the same summary.");
  simulation.def("summary", [](PySimulation& s) {
        s.check_idle("summary");
        return to_python(s.sim().summary());
      },
      "The figures summary.json would have now: a dict of numbers, strings, lists and dicts (None: no samples).");
  simulation.def("set_command", &PySimulation::set_command, "vx"_a = py::none(), "vy"_a = py::none(), "wz"_a = py::none(),
                 "body_height"_a = py::none(), "pitch"_a = py::none(), "gait"_a = py::none(), R"doc(
Replaces the config's command schedule from now on. Each argument left None keeps its value in
sim.command. vx, vy: m/s in the heading frame; wz: rad/s; body_height: m; pitch: rad, nose down
positive; gait: the name of a gait the config lists, or a gait YAML's path. ValueError for a gait
that is neither or a command the scenario cannot follow.)doc");
  simulation.def(
      "apply_push",
      [](PySimulation& s, const Vector3& force, double duration, const Vector3& point) {
        s.check_idle("apply_push");
        s.sim().apply_push(force, duration, point);
      },
      "force"_a, "duration"_a, "point"_a = Vector3::Zero(),
      "Pushes the base with force (world, N, (3,)) for duration s from now, at point (body frame, m, from the base origin).");
  simulation.def(
      "set_state",
      [](PySimulation& s, const State& state) {
        s.check_idle("set_state");
        s.sim().set_state(state);
      },
      "state"_a,
      "Puts the robot in a state (one taken from sim.state earlier, or built): base pose and twist, joint angles and "
      "rates, and the time. tau, contacts and the foot figures are outputs and are ignored.");
  simulation.def("reset", &PySimulation::reset, "seed"_a,
                 "Back to the start of the run with another seed, as if newly built (observers stay). Not with an out "
                 "directory: ValueError.");
  simulation.def("add_observer", &PySimulation::add_observer, "f"_a,
                 "Calls f(state, command) at every step with the true state and the command in force; f returning True "
                 "stops the simulation (stop_reason ('observer', ...)).");
  simulation.def("interrupt", [](PySimulation& s) { s.sim().interrupt(); },
                 "Asks a step()/run_until() in progress (in another thread) to stop at the next step, as Ctrl-C does; "
                 "the stop reason is ('interrupted', ...). Safe from any thread.");
  simulation.def_property_readonly("time", [](PySimulation& s) { return s.sim().time(); }, "Simulated time, s.");
  simulation.def_property_readonly("duration", [](PySimulation& s) { return s.sim().duration(); }, "The config's duration_s.");
  simulation.def_property_readonly("timestep", [](PySimulation& s) { return s.sim().timestep(); }, "physics.dt_s, s.");
  simulation.def_property_readonly("state", [](PySimulation& s) {
        s.check_idle("state");
        return s.sim().state();
      },
      "The true state now: a new quadsim.State (a copy).");
  simulation.def_property_readonly("command", [](PySimulation& s) {
        s.check_idle("command");
        return s.sim().command();
      },
      "The command in force now (a quadsim.MotionCommand copy).");
  simulation.def_property_readonly(
      "stop_reason",
      [](PySimulation& s) -> py::object {
        const auto& r = s.sim().stop_reason();
        if (!r) return py::none();
        using K = quadsim::StopReason::Kind;
        const char* kind = r->kind == K::kFell ? "fell" : r->kind == K::kDiverged ? "diverged" : r->kind == K::kInterrupted ? "interrupted" : "observer";
        return py::make_tuple(kind, r->where);
      },
      "None while it can go on; else (kind, where): kind 'fell', 'diverged', 'interrupted' or 'observer'.");
  simulation.def_property_readonly("robot", [](std::shared_ptr<PySimulation> s) { return PyRobot{std::move(s)}; },
                                   "The robot's model (quadsim.Robot).");
  simulation.def("describe", [](PySimulation& s) { return s.sim().describe(); },
                 "One line on what runs, as `quadsim validate` says it.");
  simulation.def("__repr__", [](PySimulation& s) {
    return "<quadsim.Simulation t=" + py::repr(py::float_(s.sim().time())).cast<std::string>() + " s: " + s.sim().describe() + ">";
  });

  m.def(
      "run",
      [](const std::filesystem::path& config, const py::object& set, const py::object& out, bool progress) {
        PySimulation s([&](quadsim::SimulationOptions o) { return quadsim::Simulation(config, std::move(o)); }, set, out,
                       progress, py::none(), py::none());
        return s.run();
      },
      "config"_a, "set"_a = py::none(), "out"_a = py::none(), "progress"_a = false,
      "The command line's run: builds, runs to duration_s, writes out (if given) and returns the summary dict.");
  m.def(
      "main",
      [](const std::vector<std::string>& argv) {
        std::vector<std::string> args = argv;
        std::vector<char*> pointers;
        for (std::string& a : args) pointers.push_back(a.data());
        pointers.push_back(nullptr);
        py::gil_scoped_release release;
        return quadsim::app::cli_main(static_cast<int>(args.size()), pointers.data());
      },
      "argv"_a,
      "Runs the `quadsim` command line with argv (argv[0] the program's name) and returns its exit code. It installs "
      "its own SIGINT/SIGTERM/SIGHUP handlers, as the executable does.");
}
