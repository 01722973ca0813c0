"""The Python module quadsim (app/python/): what issue 23 items 5 and 6 ask of it.

Run by ctest (label python): /usr/bin/python3 -m pytest tests/python with PYTHONPATH=build/python,
QUADSIM_EXE the command line's executable, in the source directory.
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import quadsim

SRC = pathlib.Path(__file__).resolve().parents[2]
EXE = pathlib.Path(os.environ.get("QUADSIM_EXE", SRC / "build" / "app" / "quadsim"))
TROT = SRC / "configs" / "trot.yaml"
STAND = SRC / "configs" / "stand.yaml"
sys.path.insert(0, str(SRC / "examples" / "python"))
import impedance_swing  # noqa: E402

NO_PLOTS = {"locomotion.plots": False}
JOINTS_PER_LEG = 3
# The swing controller's walk is judged as the issue states it: mean vx within 5 % of the command.
WALK_TOLERANCE = 0.05


def cli(*args):
    return subprocess.run([str(EXE), *map(str, args)], capture_output=True, text=True)


def test_cli_and_python_write_byte_identical_logs(tmp_path):
    run = cli("run", TROT, "--out", tmp_path / "cli", "--quiet", "--set", "duration_s=2", "--set", "locomotion.plots=false")
    assert run.returncode == 0, run.stderr
    sim = quadsim.Simulation(TROT, set={"duration_s": 2, **NO_PLOTS}, out=tmp_path / "py")
    summary = sim.run()
    assert summary["sim_time_s"] == pytest.approx(2.0)
    cli_log = (tmp_path / "cli" / "log.csv").read_bytes()
    py_log = (tmp_path / "py" / "log.csv").read_bytes()
    assert len(cli_log.splitlines()) > 100  # 2 s at the config's 100 Hz log rate
    assert py_log == cli_log


def stand_pd(robot):
    """A stateless joint PD to the standing pose: its torques are a function of the state alone."""
    kp_Nm_per_rad, kd_Nms_per_rad = 220.0, 4.0
    q_ref = np.array(robot.standing_q)

    def controller(state, command):
        return kp_Nm_per_rad * (q_ref - state.q) - kd_Nms_per_rad * state.qd

    return controller


STATE_FIELDS = ("base_position", "base_quaternion", "base_velocity", "base_angular_velocity", "q", "qd")
REPLAY_STEPS = 300  # 0.3 s at 1 kHz
# Measured: a replay after set_state(s) differs from what followed s in the first run by 4.4e-16 at
# its first step and at most 5.3e-14 (qd) after 0.3 s: set_state rounds the pose once (the base
# origin to Bullet's COM frame and back, 4e-18) and starts Bullet's contact solver cold (its
# contact caches and warm-start impulses are cleared), so the first step rounds differently and
# the stand's closed loop carries that on. Bound: 1e-10, 2000x the measured growth, and still
# 10^6 below what a wrong restore (a velocity not converted to the COM, a lost joint rate) gives.
REPLAY_BOUND = 1e-10


def stand_with_pd():
    holder = {}
    sim = quadsim.Simulation(STAND, set={"duration_s": 3}, controller=lambda s, c: holder["f"](s, c))
    holder["f"] = stand_pd(sim.robot)
    return sim


def record(sim, steps):
    states = []
    for _ in range(steps):
        assert sim.step()
        states.append(sim.state)
    return states


def worst_difference(a, b):
    worst = {f: 0.0 for f in STATE_FIELDS}
    for x, y in zip(a, b, strict=True):
        assert x.t == y.t
        for f in STATE_FIELDS:
            worst[f] = max(worst[f], float(np.max(np.abs(getattr(x, f) - getattr(y, f)))))
    return worst


def test_set_state_replays_what_followed_under_a_stateless_controller():
    sim = stand_with_pd()
    sim.run_until(1.0)
    start = sim.state
    assert start.t == pytest.approx(1.0)
    first = record(sim, REPLAY_STEPS)
    sim.set_state(start)
    assert sim.time == start.t
    replay = record(sim, REPLAY_STEPS)
    # The replay moved: the robot was not simply at rest (a test that could not fail otherwise).
    assert np.max(np.abs(first[-1].qd)) > 1e-6
    worst = worst_difference(first, replay)
    assert all(v <= REPLAY_BOUND for v in worst.values()), f"replay differs by {worst}"


def test_a_replay_from_set_state_is_bit_identical_to_another_from_the_same_state():
    # Two runs that both start at set_state(s) start equally cold: exactly the same steps follow.
    sim = stand_with_pd()
    sim.run_until(1.0)
    start = sim.state
    sim.set_state(start)
    first = record(sim, REPLAY_STEPS)
    sim.set_state(start)
    replay = record(sim, REPLAY_STEPS)
    worst = worst_difference(first, replay)
    assert all(v == 0.0 for v in worst.values()), f"replay differs by {worst}"


def test_a_user_built_state_is_accepted_by_set_state():
    sim = quadsim.Simulation(STAND, set={"duration_s": 2})
    s = quadsim.State(t=0.5, base_position=[0.0, 0.0, 0.6], q=sim.robot.standing_q)
    s.base_velocity[0] = 0.25  # the arrays are views: this writes the state
    assert s.base_velocity[0] == 0.25
    sim.set_state(s)
    got = sim.state
    assert got.t == 0.5
    assert got.base_position[2] == pytest.approx(0.6, abs=1e-9)
    assert got.base_velocity[0] == pytest.approx(0.25, abs=1e-9)
    with pytest.raises(ValueError, match="base_quaternion"):
        sim.set_state(quadsim.State(base_quaternion=[2.0, 0.0, 0.0, 0.0]))
    with pytest.raises(TypeError, match="unexpected keyword argument 'qq'"):
        quadsim.State(qq=1)


def test_python_swing_controller_walks_the_trot_at_half_a_metre_per_second():
    calls = {"n": 0}
    law = {}

    def counted(*args):  # the example's law, counted
        calls["n"] += 1
        return law["f"](*args)

    sim = quadsim.Simulation(TROT, set={"duration_s": 6, **NO_PLOTS}, swing_controller=counted)
    law["f"] = impedance_swing.impedance_swing(sim.robot)
    summary = sim.run()
    assert calls["n"] > 1000  # trotting: two legs in swing for a good part of 5 s at 1 kHz
    assert "user's swing law" in summary["controller"]
    assert not summary["fell"]
    assert summary["vx_cmd_mps"] == 0.5
    assert abs(summary["vx_mean_mps"] - 0.5) <= WALK_TOLERANCE * 0.5, summary["vx_mean_mps"]


def test_a_swing_controller_that_does_nothing_does_not_walk():
    # The walking test above can fail: with no swing torques the feet drag and the trot is lost.
    sim = quadsim.Simulation(TROT, set={"duration_s": 6, **NO_PLOTS}, swing_controller=lambda *a: np.zeros(3))
    summary = sim.run()
    assert summary["fell"] or abs(summary["vx_mean_mps"] - 0.5) > WALK_TOLERANCE * 0.5


def test_bad_set_key_raises_value_error_with_the_cli_message():
    run = cli("run", TROT, "--set", "locomotion.nope=1")
    assert run.returncode == 2
    prefix = "quadsim: error: "
    assert run.stderr.startswith(prefix)
    expected = run.stderr[len(prefix):].rstrip("\n")
    with pytest.raises(ValueError) as dict_form:
        quadsim.Simulation(TROT, set={"locomotion.nope": 1})
    assert str(dict_form.value) == expected
    with pytest.raises(ValueError) as list_form:
        quadsim.Simulation(TROT, set=["locomotion.nope=1"])
    assert str(list_form.value) == expected
    assert isinstance(dict_form.value, quadsim.InputError)


def test_a_bad_value_raises_value_error_with_the_cli_message():
    run = cli("run", TROT, "--set", "duration_s=-1")
    assert run.returncode == 2
    with pytest.raises(ValueError) as e:
        quadsim.Simulation(TROT, set={"duration_s": -1})
    assert str(e.value) == run.stderr[len("quadsim: error: "):].rstrip("\n")


def test_a_terrain_check_and_a_swing_leg_check_raise_the_validate_message():
    # Terrain::check and SwingLegConfig::check run where every entry point reads the config:
    # quadsim validate and the Python Simulation give the same line.
    cases = [
        (TROT, {"terrain.type": "heightfield", "terrain.amplitude_m": 0.05, "terrain.size_m": 1}, "terrain.flat_radius_m"),
        (SRC / "configs" / "swing_leg_analytic.yaml", {"swing_leg.plant": "bullet"}, "swing_leg.urdf"),
    ]
    for config, overrides, key in cases:
        args = [a for k, v in overrides.items() for a in ("--set", f"{k}={v}")]
        run = cli("validate", config, *args)
        assert run.returncode == 2, run.stdout
        expected = run.stderr[len("quadsim: error: "):].rstrip("\n")
        assert key in expected
        with pytest.raises(ValueError) as e:
            quadsim.Simulation(config, set=overrides)
        assert str(e.value) == expected


def test_sigint_interrupts_run_until_with_keyboard_interrupt():
    sim = quadsim.Simulation(TROT, set={"duration_s": 600, **NO_PLOTS})
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run_until(600.0)
    finally:
        timer.cancel()
    # Stopped within a few steps of the signal: far below the target, the simulation marked interrupted.
    assert 0.0 < sim.time < 100.0
    assert sim.stop_reason is not None and sim.stop_reason[0] == "interrupted"
    assert sim.step() is False
    assert sim.summary()["interrupted"] is True


def test_an_exception_in_a_python_controller_propagates_out_of_step():
    def controller(state, command):
        if state.t >= 0.05:
            raise ZeroDivisionError("from the controller")
        return np.zeros(12)

    sim = quadsim.Simulation(STAND, set={"duration_s": 2}, controller=controller)
    with pytest.raises(ZeroDivisionError, match="from the controller"):
        sim.run_until(1.0)
    assert sim.time == pytest.approx(0.05, abs=1.5e-3)
    assert sim.stop_reason[0] == "interrupted"


def test_a_controller_returning_the_wrong_shape_raises_value_error():
    sim = quadsim.Simulation(STAND, set={"duration_s": 2}, controller=lambda s, c: [0.0] * 11)
    with pytest.raises(ValueError, match="expected 12 joint torques"):
        sim.step(10)


def test_the_gil_is_released_while_stepping():
    sim = quadsim.Simulation(TROT, set={"duration_s": 10, **NO_PLOTS})
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        time.sleep(0.05)
        before = count[0]
        t0 = time.perf_counter()
        sim.run_until(3.0)
        wall_s = time.perf_counter() - t0
        during = count[0] - before
    finally:
        stop.set()
        thread.join()
    # A held GIL would let the thread run only between Python bytecodes of this thread, i.e. never
    # inside run_until; released, it counts at Python's speed (~10^7/s) for a part of the run.
    assert sim.time == pytest.approx(3.0)
    assert during > 10000, f"the other thread counted {during} in {wall_s:.3f} s of run_until"


def test_summary_keys_equal_summary_json_keys(tmp_path):
    sim = quadsim.Simulation(TROT, set={"duration_s": 1.5, **NO_PLOTS}, out=tmp_path / "o")
    sim.run_until(1.5)
    during = sim.summary()
    final = sim.finish()
    written = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert final == written  # every figure, as the same type (ints as int, nested dicts and lists)
    # Before finish() all figures but the outputs' own: the video's and the report's (written by finish()).
    assert set(during) | {"video", "report_wall_s"} == set(written)
    assert final["steps"] == written["steps"] and isinstance(final["steps"], int)
    assert final["vx_mean_mps"] == written["vx_mean_mps"]


def test_robot_model_matches_finite_differences_of_the_leg():
    sim = quadsim.Simulation(STAND, set={"duration_s": 1})
    robot = sim.robot
    assert robot.leg_names == ["FR", "FL", "RR", "RL"]
    assert len(robot.joint_names) == 12 and len(robot.foot_names) == 4
    assert robot.total_mass > 10.0
    assert np.all(robot.q_min < robot.q_max) and np.all(robot.torque_limit > 0)
    step_rad = 1e-6
    # Central differences of foot_position: O(h^2) truncation plus rounding, far below 1e-6 m/rad.
    jacobian_tolerance = 1e-6
    for l, leg in enumerate(robot.legs):
        q = robot.standing_q[JOINTS_PER_LEG * l:JOINTS_PER_LEG * (l + 1)]
        J = leg.jacobian(q)
        for k in range(3):
            dq = np.zeros(3)
            dq[k] = step_rad
            fd = (leg.foot_position(q + dq) - leg.foot_position(q - dq)) / (2 * step_rad)
            assert np.max(np.abs(fd - J[:, k])) < jacobian_tolerance
        M = leg.mass_matrix(q)
        assert np.allclose(M, M.T) and np.all(np.linalg.eigvalsh(M) > 0)
        assert leg.coriolis(q, np.zeros(3)) == pytest.approx(np.zeros((3, 3)))
        assert np.linalg.norm(leg.gravity(q)) > 0.0
    assert robot.legs[0].hip_position()[0] > 0 and robot.legs[0].hip_position()[1] < 0  # FR: front, right


def test_set_command_keeps_what_is_not_given_and_observers_stop():
    sim = quadsim.Simulation(TROT, set={"duration_s": 5, **NO_PLOTS})
    sim.run_until(1.2)
    height = sim.command.body_height
    sim.set_command(vx=0.3, wz=0.2)
    c = sim.command
    assert (c.vx, c.wz, c.body_height, c.gait) == (0.3, 0.2, height, "trot")
    with pytest.raises(ValueError, match="gait"):
        sim.set_command(gait="no_such_gait")
    seen = []
    sim.add_observer(lambda s, cmd: seen.append(s.t) or s.t >= 1.5)
    assert sim.run_until(4.0) is False
    assert sim.stop_reason[0] == "observer"
    assert seen[-1] == pytest.approx(1.5, abs=1e-3)


def test_python_m_quadsim_runs_the_command_line(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(pathlib.Path(quadsim.__file__).parents[1]))
    run = subprocess.run([sys.executable, "-m", "quadsim", "run", str(TROT), "--out", str(tmp_path / "m"), "--quiet",
                          "--set", "duration_s=0.5", "--set", "locomotion.plots=false", "--json"],
                         capture_output=True, text=True, env=env)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["steps"] == 500
    bad = subprocess.run([sys.executable, "-m", "quadsim", "run", str(TROT), "--set", "nope=1"],
                         capture_output=True, text=True, env=env)
    assert bad.returncode == 2 and bad.stderr == cli("run", TROT, "--set", "nope=1").stderr


def test_run_returns_the_summary_as_the_cli_writes_it(tmp_path):
    summary = quadsim.run(TROT, set={"duration_s": 1, **NO_PLOTS}, out=tmp_path / "r")
    written = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["steps"] == written["steps"] == 1000
    doc = quadsim.Simulation.__init__.__doc__
    assert "config: os.PathLike" in doc and "swing_controller: object = None" in doc


def test_interrupt_from_another_thread_stops_run_until():
    sim = quadsim.Simulation(TROT, set={"duration_s": 600, **NO_PLOTS})
    timer = threading.Timer(0.2, sim.interrupt)
    timer.start()
    try:
        assert sim.run_until(600.0) is False
    finally:
        timer.cancel()
    assert 0.0 < sim.time < 100.0
    assert sim.stop_reason == ("interrupted", "interrupt()")


def test_from_yaml_steps_as_the_file_does():
    from_text = quadsim.Simulation.from_yaml(TROT.read_text(), TROT.parent, set={"duration_s": 1})
    from_file = quadsim.Simulation(TROT, set={"duration_s": 1})
    from_text.step(300)
    from_file.step(300)
    assert np.array_equal(from_text.state.q, from_file.state.q)
    assert from_text.state.t == from_file.state.t == pytest.approx(0.3)


def stand_pd_targets(robot):
    """stand_pd's law as the motors' PD: a quadsim.JointCommand of targets and gains, no torque."""
    kp_Nm_per_rad, kd_Nms_per_rad = 220.0, 4.0
    command = quadsim.JointCommand(q_des=np.array(robot.standing_q), kp=np.full(12, kp_Nm_per_rad),
                                   kd=np.full(12, kd_Nms_per_rad))
    return lambda state, motion: command


def stand_states(make, steps=500):
    holder = {}
    sim = quadsim.Simulation(STAND, set={"duration_s": 1}, controller=lambda s, c: holder["f"](s, c))
    holder["f"] = make(sim.robot)
    return record(sim, steps)


def test_a_python_controller_returning_a_joint_command_stands_as_the_same_pd_sent_as_torques():
    torques = stand_states(stand_pd)
    targets = stand_states(stand_pd_targets)
    worst = worst_difference(torques, targets)
    # The low-level loop evaluates the same law on the same state every physics step: the same steps, to the bit.
    assert all(v == 0.0 for v in worst.values()), f"PD targets differ from PD torques by {worst}"
    assert targets[-1].base_position[2] > 0.4  # it stands: the targets did something


def test_a_joint_command_with_a_negative_gain_is_a_value_error_naming_the_field():
    bad = quadsim.JointCommand(kp=np.full(12, -1.0))
    sim = quadsim.Simulation(STAND, set={"duration_s": 1}, controller=lambda s, c: bad)
    with pytest.raises(ValueError, match=r"JointCommand\.kp\[0\]: value -1, expected a finite number >= 0"):
        sim.step()
