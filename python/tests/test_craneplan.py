"""The Python package against the command line and against what a plan must be."""

import concurrent.futures
import json
import math
import threading
import tomllib

import numpy as np
import pytest

import craneplan
from conftest import EXAMPLES, ROOT, TWO_AXIS_EXAMPLES, cli_json, without_timing

PAPER = ROOT / "examples" / "paper-simulation.toml"


def paper_tables(**changes):
    """The paper's simulation case as nested dicts, with `changes` ({"table": {...}})."""
    with open(PAPER, "rb") as f:
        tables = tomllib.load(f)
    for table, keys in changes.items():
        tables.setdefault(table, {}).update(keys)
    return tables


def test_the_papers_case_plans_in_7_68_s_with_a_proven_certificate():
    plan = craneplan.plan(craneplan.Problem.from_toml(PAPER))
    assert plan.status == "optimal"
    assert plan.samples == 384
    assert plan.sample_period == 0.02
    assert plan.arrival_time == pytest.approx(7.68, abs=1e-12)
    assert plan.certificate["farkas"]["proven"] is True
    tr = plan.trajectory
    assert set(tr) >= {"t", "x", "v", "theta", "omega", "a"}
    assert all(column.dtype == np.float64 for column in tr.values())
    assert len(tr["t"]) == plan.samples + 1
    assert tr["x"][-1] == pytest.approx(10.0, abs=1e-5)
    assert np.max(np.abs(tr["theta"])) <= 0.1 * (1 + 1e-6)
    assert np.max(np.abs(tr["v"])) <= 2.0 * (1 + 1e-6)


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_to_dict_is_the_command_lines_json_on_every_example(cli, example):
    code, expected = cli_json(cli, "plan", example)
    plan = craneplan.plan(craneplan.Problem.from_toml(example))
    assert code == (0 if plan.status == "optimal" else 1)
    assert without_timing(plan.to_dict()) == without_timing(expected)


@pytest.mark.parametrize("example", TWO_AXIS_EXAMPLES, ids=lambda p: p.name)
def test_a_two_axis_plan_and_comparison_are_the_command_lines(cli, example):
    problem = craneplan.Problem.from_toml(example)
    code, expected = cli_json(cli, "plan", example)
    plan = craneplan.plan(problem)
    assert code == (0 if plan.status == "optimal" else 1)
    assert without_timing(plan.to_dict()) == without_timing(expected)
    assert plan["axes"] == 2
    tr = plan.trajectory
    assert len(tr["y"]) == len(tr["x"]) == plan.samples + 1
    _, expected = cli_json(cli, "compare", example)
    assert without_timing(craneplan.compare(problem).to_dict()) == without_timing(expected)


@pytest.mark.parametrize("example", TWO_AXIS_EXAMPLES[:1], ids=lambda p: p.name)
def test_a_two_axis_simulation_is_the_command_lines_open_loop_only(cli, example):
    problem = craneplan.Problem.from_toml(example)
    simulation = craneplan.simulate(problem)
    _, expected = cli_json(cli, "simulate", example)
    assert without_timing(simulation.to_dict()) == without_timing(expected)
    assert simulation.to_dict()["pendulum"] == "spherical"
    assert simulation.status == "optimal"
    with pytest.raises(craneplan.ProblemError, match="open loop only"):
        craneplan.simulate(problem, controller="pd")


@pytest.mark.parametrize("example", TWO_AXIS_EXAMPLES, ids=lambda p: p.name)
def test_a_two_axis_problem_s_dict_plans_what_its_file_does(cli, example):
    problem = craneplan.Problem.from_toml(example)
    tables = problem.to_dict()
    assert isinstance(tables["target"]["position"], list), tables["target"]
    assert len(tables["target"]["position"]) == 2
    assert tables["planner"]["swing_limit"] in ("total", "per_axis")
    again = craneplan.Problem.from_dict(tables)
    assert again.to_dict() == tables
    _, expected = cli_json(cli, "plan", example)
    assert without_timing(craneplan.plan(again).to_dict()) == without_timing(expected)


def test_reference_method_gives_the_command_lines_answer(cli):
    _, expected = cli_json(cli, "plan", PAPER, "--method", "reference")
    plan = craneplan.plan(PAPER, method="reference")
    assert without_timing(plan.to_dict()) == without_timing(expected)
    assert plan.to_dict()["method"] == "reference"


def test_compare_evaluate_and_simulate_are_the_command_lines(cli, tmp_path):
    problem = craneplan.Problem.from_toml(PAPER)
    _, expected = cli_json(cli, "compare", PAPER)
    assert without_timing(craneplan.compare(problem).to_dict()) == without_timing(expected)

    _, expected = cli_json(cli, "simulate", PAPER, "--controller", "pd")
    simulation = craneplan.simulate(problem, controller="pd")
    assert without_timing(simulation.to_dict()) == without_timing(expected)
    # PD tracks the plan; on eq. (1) the paper's plan swings 0.1002 rad, past the limit.
    assert simulation.to_dict()["max_tracking_error"] < 1e-6
    assert simulation.passed is False
    assert simulation.trajectory["x"][-1] == pytest.approx(10.0, abs=1e-6)

    code, out, _ = cli("plan", PAPER, "--format", "csv")
    assert code == 0
    recording = tmp_path / "run.csv"
    recording.write_text(out)
    _, expected = cli_json(cli, "evaluate", PAPER, "--trajectory", recording)
    from_csv = craneplan.evaluate(problem, recording)
    assert without_timing(from_csv.to_dict()) == without_timing(expected)
    assert from_csv.passed is True


@pytest.mark.parametrize("example", TWO_AXIS_EXAMPLES[:1], ids=lambda p: p.name)
def test_a_two_axis_evaluation_is_the_command_lines_from_a_file_and_from_columns(
    cli, example, tmp_path
):
    problem = craneplan.Problem.from_toml(example)
    code, out, _ = cli("plan", example, "--format", "csv")
    assert code == 0
    recording = tmp_path / "run.csv"
    recording.write_text(out)
    _, expected = cli_json(cli, "evaluate", example, "--trajectory", recording)
    from_csv = craneplan.evaluate(problem, recording)
    assert without_timing(from_csv.to_dict()) == without_timing(expected)
    assert from_csv.passed is True
    assert from_csv["efficiency"] == 1.0
    # The trolley columns of both axes as arrays: both swings simulated, the same verdict.
    tr = craneplan.plan(problem).trajectory
    names = ["t", "x", "v", "a", "y", "v_y", "a_y"]
    from_columns = craneplan.evaluate(problem, {name: tr[name] for name in names})
    assert from_columns.passed is True
    assert from_columns["max_total_swing"] == pytest.approx(expected["max_total_swing"], abs=1e-6)
    # Twice as fast in time: the total swing breaks its limit.
    fast = craneplan.evaluate(problem, {"t": tr["t"] / 2, "x": tr["x"], "y": tr["y"]})
    assert fast.passed is False
    assert any(v["limit"] == "total_swing" for v in fast["violations"])


def test_evaluate_takes_numpy_columns_and_judges_them():
    problem = craneplan.Problem.from_toml(PAPER)
    tr = craneplan.plan(problem).trajectory
    passed = craneplan.evaluate(problem, {"t": tr["t"], "x": tr["x"], "v": tr["v"], "a": tr["a"]})
    assert passed.passed is True
    assert passed.arrival_time == pytest.approx(7.68, abs=0.03)
    # The same motion twice as fast in time breaks the limits.
    fast = craneplan.evaluate(problem, {"t": tr["t"] / 2, "x": tr["x"]})
    assert fast.passed is False
    assert fast.to_dict()["violations"]


def test_from_dict_and_to_dict_round_trip_to_the_same_plan():
    problem = craneplan.Problem.from_dict(paper_tables())
    tables = problem.to_dict()
    assert tables["crane"]["rope_length"] == 1.2
    assert tables["target"]["position"] == 10.0
    assert craneplan.Problem.from_dict(tables).to_dict() == tables
    first = without_timing(craneplan.plan(problem).to_dict())
    again = without_timing(craneplan.plan(craneplan.Problem.from_dict(tables)).to_dict())
    assert first == again
    # numpy numbers are numbers.
    numpy_tables = paper_tables(target={"position": np.float64(4.0)})
    assert craneplan.plan(numpy_tables).arrival_time < 7.68


@pytest.mark.parametrize(
    "changes, fragment",
    [
        ({"crane": {"rope_length": -1.2}}, "crane.rope_length = -1.2: must be > 0 (m)"),
        ({"limits": {"velocity": 1e300}}, "limits.velocity"),
        ({"crane": {"rope_lenght": 1.2}}, "unknown key crane.rope_lenght"),
        ({"planner": {"model": "quadratic"}}, "planner.model"),
        ({"crane": {"gravity": None}}, "crane.gravity is null"),
    ],
)
def test_bad_input_raises_problem_error_with_the_command_lines_message(
    cli, tmp_path, changes, fragment
):
    tables = paper_tables(**changes)
    with pytest.raises(craneplan.ProblemError) as raised:
        craneplan.Problem.from_dict(tables)
    assert isinstance(raised.value, ValueError)
    assert fragment in str(raised.value)
    if None in [v for keys in changes.values() for v in keys.values()]:
        return  # TOML cannot write a null: the command line never sees one.
    # The same problem as a file: the command line's message, line number aside.
    path = tmp_path / "bad.toml"
    path.write_text(
        "\n".join(
            f"[{table}]\n" + "\n".join(f"{k} = {json.dumps(v)}" for k, v in keys.items())
            for table, keys in tables.items()
        )
    )
    code, _, err = cli("plan", path)
    assert code == 2
    with pytest.raises(craneplan.ProblemError) as from_file:
        craneplan.Problem.from_toml(path)
    assert err.strip() == f"craneplan: {from_file.value}"
    assert fragment in str(from_file.value)


def test_bad_arguments_raise_problem_error():
    problem = craneplan.Problem.from_toml(PAPER)
    for call in [
        lambda: craneplan.plan(problem, method="quick"),
        lambda: craneplan.plan(problem, time_limit=-1.0),
        lambda: craneplan.simulate(problem, controller="pid"),
        lambda: craneplan.evaluate(problem, {"x": [0.0, 1.0]}),
        lambda: craneplan.evaluate(problem, {"t": [0.0, 1.0], "x": [0.0, 1.0], "speed": [0, 0]}),
        lambda: craneplan.Problem.from_toml(ROOT / "no-such-file.toml"),
    ]:
        with pytest.raises(craneplan.ProblemError):
            call()


def test_no_plan_is_a_plan_whose_status_says_so(cli, tmp_path):
    tables = paper_tables(planner={"max_duration": 5.0})
    plan = craneplan.plan(tables)
    assert plan.status == "infeasible"
    assert plan.arrival_time is None and plan.samples is None
    assert plan.trajectory == {}
    assert plan.message
    assert craneplan.simulate(tables).status == "infeasible"


def test_a_thread_pool_plans_several_moves_at_once():
    targets = [2.0, 4.0, 6.0, 8.0, 10.0, 12.0]
    problems = [craneplan.Problem.from_dict(paper_tables(target={"position": x})) for x in targets]
    alone = [craneplan.plan(p).arrival_time for p in problems]
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        together = list(pool.map(lambda p: craneplan.plan(p).arrival_time, problems))
    assert together == alone
    assert all(a < b for a, b in zip(alone, alone[1:]))


def test_planning_releases_the_interpreter():
    # While one thread plans (the reference path: hundreds of milliseconds), another
    # runs Python: it could not if the plan held the interpreter.
    ticks = []
    planning = threading.Event()
    done = threading.Event()

    def count():
        planning.wait()
        while not done.is_set():
            ticks.append(1)

    counter = threading.Thread(target=count)
    counter.start()
    problem = craneplan.Problem.from_toml(PAPER)
    planning.set()
    try:
        before = len(ticks)
        plan = craneplan.plan(problem, method="reference")
        during = len(ticks) - before
    finally:
        done.set()
        counter.join()
    assert plan.status == "optimal"
    assert during > 1000


def test_the_example_script_plans_the_papers_case(tmp_path):
    import subprocess
    import sys

    script = ROOT / "python" / "examples" / "plot_paper.py"
    done = subprocess.run(
        [sys.executable, script, tmp_path / "paper.png"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("optimal: 384 samples of 0.02 s, arrives at 7.68 s\n")
    assert "N* - 1 proven infeasible: True" in done.stdout
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed" in done.stderr
    else:
        assert (tmp_path / "paper.png").stat().st_size > 10_000


def test_docstrings_everywhere():
    for name in craneplan.__all__:
        item = getattr(craneplan, name)
        if callable(item):
            assert item.__doc__, name
    assert not math.isnan(craneplan.plan(PAPER).arrival_time)


def test_binding_sensitivity_and_requirement_are_the_command_lines(cli, tmp_path):
    _, expected = cli_json(cli, "plan", PAPER, "--sensitivity")
    plan = craneplan.plan(PAPER, sensitivity=True)
    assert without_timing(plan.to_dict()) == without_timing(expected)
    assert plan.sensitivity["swing"] == -0.02
    assert sum(b["share"] for b in plan.binding) == pytest.approx(1.0, abs=1e-12)
    assert plan.requirement is None

    path = tmp_path / "in-7.5-s.toml"
    path.write_text(PAPER.read_text().replace("[planner]", "[requirement]\narrival_time = 7.5\n\n[planner]", 1))
    code, expected = cli_json(cli, "plan", path)
    assert code == 1
    plan = craneplan.plan(path)
    assert without_timing(plan.to_dict()) == without_timing(expected)
    assert plan.status == "optimal"
    assert plan.requirement["met"] is False and plan.requirement["proven"] is True
    assert 0.03 < plan.requirement["shortfall"] < 0.06


def test_a_velocity_target_ends_at_the_speed_with_the_swing_at_rest():
    tables = paper_tables()
    tables["target"] = {"velocity": 2.0}
    problem = craneplan.Problem.from_dict(tables)
    assert problem.to_dict()["target"] == {"velocity": 2.0}
    assert "m/s" in repr(problem)
    plan = craneplan.plan(problem)
    assert plan.status == "optimal"
    assert plan.certificate["farkas"]["proven"]
    tr = plan.trajectory
    assert tr["v"][-1] == pytest.approx(2.0, abs=1e-9)
    assert abs(tr["theta"][-1]) < 1e-9 and abs(tr["omega"][-1]) < 1e-9
    # Not both kinds of target at once.
    tables["target"]["position"] = 10.0
    with pytest.raises(craneplan.ProblemError, match="cannot be given with target.position"):
        craneplan.Problem.from_dict(tables)


def test_replanning_is_the_command_lines_and_removes_a_gusts_swing(cli):
    tables = paper_tables(
        disturbance={"kind": "gust", "time": 2.0, "force": 0.5, "duration": 0.5}
    )
    problem = craneplan.Problem.from_dict(tables)
    replanned = craneplan.simulate(problem, controller="replan", replan_period=0.1).to_dict()
    tracked = craneplan.simulate(problem, controller="pd").to_dict()
    assert replanned["replans"] == 143
    assert replanned["residual_swing"] < 1e-4 < tracked["residual_swing"]
    assert set(replanned["replan_time_ms"]) == {"median", "p99", "max"}
    with pytest.raises(craneplan.ProblemError, match="replan_period|--replan-period"):
        craneplan.simulate(problem, controller="pd", replan_period=0.1)
