"""The contact level on a given object motion (``plan_contacts``): the paper's strategy
for the sagittal unpeg (Sec. V, Fig. 8a). The search finds such a plan itself through
supported pivots (46 steps, 12 contact calls: tests/regression/baseline.json); these tests
check the strategy apart from the search, and why the bar is laid across the hole."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tests.paths import SCENARIOS
from tests.scenes import square_in_box
from vimiqp.geometry.collision import free_space
from vimiqp.motion.sampling import first_collision, knots, pivot_motion, vertex_supports
from vimiqp.scenario.reader import load_scenario
from vimiqp.search.forward import plan_contacts
from vimiqp.verify import verify_plan

RIM = np.array([-0.1101, 0.0])  # the hole's left rim corner


def _unpeg_legs(stand: tuple[float, float, float] = (-0.19, 0.3, 0.0),
                pivot: np.ndarray = RIM) -> list[np.ndarray]:
    """Lift out of the hole, set down on the left floor with a corner on the rim, pivot
    about the rim by -90 degrees in three turns so the bar lies across the hole, slide.
    Each leg first rests ``dwell_steps`` so the fingers can regrasp."""
    scenario = load_scenario(SCENARIOS / "unpeg.yaml")
    o, free = scenario.planner, free_space(scenario.environment)
    legs, pose = [], scenario.start.as_tuple()
    ends = [(0.0, 0.3, 0.0), stand, -30, -60, -90, scenario.goal.as_tuple()]
    for end in ends:
        if isinstance(end, tuple):
            moves = knots([pose, end], o)
        else:
            turn = pivot_motion(free, scenario.object, pose, pivot, math.radians(end), o)
            assert turn is not None
            moves = turn.poses
        if len(moves) == 0:  # already there
            continue
        assert first_collision(free, scenario.object, pose, moves) is None
        legs.append(np.vstack([[pose] * o.dwell_steps, moves]))
        pose = tuple(float(v) for v in moves[-1])
    return legs


@pytest.mark.slow
def test_paper_unpeg_strategy_lands_and_passes_verify() -> None:
    """The paper's strategy, scripted: lift, stand on the left floor with a corner on the
    rim, three turns about the rim, slide. The last turn lays the bar across the hole,
    its far end hovering millimetres above the floor, so the fingers and the rim alone
    hold it there (mu = 0.1): squeezed end to end (facets 0 and 2, 1.6-2.4 N each), the
    rim carrying about 1 N. From session 16 to 24 the second turn (leg 3) was proven
    infeasible from the contacts the earlier windows kept; since session 25's exact
    torque at the window's boundary (``add_exact_from_boundary``) those windows keep
    contacts from which it lands, and the plan passes ``verify``. The stand already
    rests on the rim."""
    scenario = load_scenario(SCENARIOS / "unpeg.yaml")
    options = scenario.planner.with_overrides(time_limit=120.0)
    plan = plan_contacts(scenario, _unpeg_legs(), options, final_cost=False)
    assert plan.status == "solved", plan.message
    assert verify_plan(plan).passed
    at_rim = [f for s in plan.steps for f in s.environment_forces
              if np.hypot(*(np.asarray(f.point) - RIM)) < 1e-4]
    assert at_rim


@pytest.mark.slow
def test_bar_cannot_be_laid_flat_onto_a_finger() -> None:
    """The same turns about the bar's own corner on the right floor end with the bar flat
    on the floor: the finger that holds it back from below would be crushed, and with
    mu = 0.1 nothing else can (a push on the far end slides the corner). Infeasible at
    the third turn (leg 4) already, given the contacts kept before it (the second turn with
    the contacts of pyomo's HiGHS interface before issue #16; the last before issue #13's
    exact contacts), which is why the paper's strategy lays it across the hole."""
    scenario = load_scenario(SCENARIOS / "unpeg.yaml")
    legs = _unpeg_legs(stand=(0.22, 0.3, 0.0), pivot=np.array([0.30, 0.0]))
    plan = plan_contacts(scenario, legs[:5], scenario.planner, final_cost=False)
    assert plan.status == "infeasible"
    assert plan.message.startswith("leg 4 ")


def test_supports_prefer_a_pose_where_the_bar_can_stand() -> None:
    """Above the hole, at 0 degrees, the bar can be set with a corner on either rim. Those
    over the hole would tip in; standing on the floor with its right corner on the left
    rim (x = -0.19) or its left corner on the right rim (x = 0.19) it rests, so those come
    first, nearest first among equals."""
    scenario = load_scenario(SCENARIOS / "unpeg.yaml")
    free = free_space(scenario.environment)
    region = free.buffer(0)  # anywhere free
    supports = vertex_supports(free, scenario.object, (0.0, 0.3, 0.0), region, gravity=True)
    first_two = sorted(round(pose[0], 4) for pose, _ in supports[:2])
    assert first_two == [-0.1901, 0.1901]
    pose, corner = next((p, c) for p, c in supports if abs(p[0] + 0.1901) < 1e-9)
    assert np.allclose(corner, RIM) and abs(pose[1] - 0.3) < 1e-9
    # Without gravity (traversal plane) only distance counts: a rim pose over the hole first.
    flat = vertex_supports(free, scenario.object, (0.0, 0.3, 0.0), region, gravity=False)
    assert abs(flat[0][0][0]) < 0.05


def _write_motion(path: Path, legs: list[np.ndarray]) -> Path:
    text = "x,y,theta  # metres, radians\n" + "\n\n".join(
        "\n".join(",".join(repr(float(v)) for v in pose) for pose in leg) for leg in legs)
    path.write_text(text + "\n", encoding="utf-8")
    return path


@pytest.mark.slow
def test_cli_contacts_writes_a_verified_plan(tmp_path: Path) -> None:
    """The square pushed 0.2 m along the floor: a motion the user gives as one leg."""
    from click.testing import CliRunner

    from vimiqp.cli.main import cli

    scene = tmp_path / "slide.yaml"
    scene.write_text(square_in_box("slide", goal="[0.2, 0.1, 0]"), encoding="utf-8")
    scenario = load_scenario(scene)
    legs = [knots([scenario.start.as_tuple(), scenario.goal.as_tuple()], scenario.planner)]
    motion = _write_motion(tmp_path / "slide.csv", legs)
    result = CliRunner().invoke(cli, ["contacts", str(scene), str(motion),
                                      "--out", str(tmp_path), "--no-cost", "--no-render", "-q"])
    assert result.exit_code == 0, result.output
    assert "slide: solved" in result.output and "verify: pass" in result.output
    assert (tmp_path / "slide" / "plan.json").exists()


def test_cli_contacts_rejects_a_motion_that_misses_the_goal(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from vimiqp.cli.main import cli

    motion = _write_motion(tmp_path / "short.csv", _unpeg_legs()[:2])
    result = CliRunner().invoke(cli, ["contacts", str(SCENARIOS / "unpeg.yaml"), str(motion),
                                      "--out", str(tmp_path), "-q"])
    assert result.exit_code == 2
    # the unpeg's goal (0.6, 0.08, -90 deg) and where the two legs end, as plain numbers
    assert "must end at the goal pose (0.6, 0.08, -1.5708)" in result.stderr
    assert "it ends at (-0.19, 0.3, 0)" in result.stderr and "np." not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_cli_contacts_names_the_line_of_a_malformed_row(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from vimiqp.cli.main import cli

    motion = tmp_path / "bad.csv"
    motion.write_text("x,y,theta\n0.0,-0.2,0.0\n0.0,-0.19\n", encoding="utf-8")
    result = CliRunner().invoke(cli, ["contacts", str(SCENARIOS / "unpeg.yaml"), str(motion),
                                      "--out", str(tmp_path), "-q"])
    assert result.exit_code == 2
    assert f"{motion}:3: expected x,y,theta" in result.stderr
    assert not (tmp_path / "unpeg").exists()
