"""``vimiqp verify``: exit 0 on exact plans, 1 naming the broken rule, 2 on malformed files."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest
from click.testing import CliRunner

from tests import synthetic_plans as sp
from tests.scenes import SQUARE_TEXT
from vimiqp.cli.main import cli
from vimiqp.planfile import Plan, plan_to_dict, write_plan


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(cli, ["verify", *args])
    return result.exit_code, result.stdout, result.stderr


def saved(plan: Plan, tmp_path: Path) -> str:
    return str(write_plan(plan, tmp_path / "plan.json"))


@pytest.mark.parametrize("build", sp.ALL_PLANS.values(), ids=sp.ALL_PLANS.keys())
def test_exact_plans_exit_0(build: Callable[[], Plan], tmp_path: Path) -> None:
    code, out, err = run(saved(build(), tmp_path))
    assert code == 0, err
    assert "torque balance" in out and "FAIL" not in out


CORRUPTED = {
    "finger outside cone": (lambda: sp.finger_outside_cone(sp.block_carried()), 3, "finger cone"),
    "finger off facet": (lambda: sp.finger_off_facet(sp.block_carried()), 3, "finger on facet"),
    "sliding sticking finger": (lambda: sp.sticking_drift(sp.block_carried()), 3,
                                "finger sticking"),
    "sunk into floor": (lambda: sp.sunk(sp.block_resting_on_floor()), 2, "penetration"),
    "weight unbalanced": (lambda: sp.force_removed(sp.block_resting_on_floor()), 5,
                          "force balance"),
    "wrong goal": (lambda: sp.wrong_goal(sp.block_carried()), 1, "endpoint position"),
    "ground force not opposing": (lambda: sp.ground_not_opposing(sp.block_pushed_traversal()), 4,
                                  "ground force opposes motion"),
    # the exploits of issue 13 (a)-(e)
    "no ground friction": (lambda: sp.no_ground_friction(sp.block_pushed_traversal()), 4,
                           "ground force sum while sliding"),
    "friction pushes forward": (lambda: sp.friction_pushes_forward(sp.block_slid_on_floor()), 4,
                                "environment maximum dissipation"),
    "finger under the block": (lambda: sp.finger_under_block(sp.block_resting_on_floor()), 3,
                               "finger in free space"),
    "tilted floor normals": (sp.tilted_floor_normals, 4, "environment normal matches geometry"),
    "facet change in contact": (lambda: sp.facet_change_in_contact(sp.block_regrasped_on_floor()),
                                3, "finger facet change"),
}


@pytest.mark.parametrize("case", CORRUPTED.values(), ids=CORRUPTED.keys())
def test_corrupted_plans_exit_1_naming_the_rule(case, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    build, rule, name = case
    code, out, err = run(saved(build(), tmp_path))
    assert code == 1
    last = err.strip().splitlines()[-1]
    assert "verification failed" in last and f"rule {rule} ({name}" in last
    assert "FAIL" in out


def test_json_output_is_the_verification(tmp_path: Path) -> None:
    code, out, _ = run(saved(sp.force_removed(sp.block_resting_on_floor()), tmp_path), "--json")
    data = json.loads(out)
    assert code == 1 and data["passed"] is False
    balance = next(c for c in data["checks"] if c["name"] == "force balance")
    assert balance["passed"] is False and balance["value"] == pytest.approx(0.5)


def _malformed(tmp_path: Path, text: str) -> tuple[int, str, str]:
    path = tmp_path / "bad.json"
    path.write_text(text, encoding="utf-8")
    return run(str(path))


def _plan_text(edit: Callable[[dict], None],  # type: ignore[type-arg]
               build: Callable[[], Plan] = sp.block_carried) -> str:
    data = plan_to_dict(build())
    edit(data)
    return json.dumps(data)  # json allows NaN unless told otherwise: that is the point


MALFORMED = {
    "not json": ("{ this is not json", "not JSON"),
    "missing key": (_plan_text(lambda d: d["object"].pop("mass")), "object.mass: missing"),
    # issue 13: a plan without steps is malformed, not a plan that fails verification
    "missing steps": (_plan_text(lambda d: d.pop("steps")), "bad.json: steps: missing"),
    "missing status": (_plan_text(lambda d: d.pop("status")), "status: missing"),
    "missing facet": (_plan_text(lambda d: d["steps"][1]["fingers"][0].pop("facet")),
                      "steps[1].fingers[0].facet: missing"),
    "missing step time": (_plan_text(lambda d: d["steps"][4].pop("t")), "steps[4].t: missing"),
    "missing normal": (_plan_text(lambda d: d["steps"][0]["environment_forces"][1].pop("normal"),
                                  sp.block_resting_on_floor),
                       "steps[0].environment_forces[1].normal: missing"),
    "wrong type": (_plan_text(lambda d: d.update(dt="fast")), "dt: expected a finite number"),
    "nan": (_plan_text(lambda d: d["steps"][2].update(pose=[0.0, float("nan"), 0.0])),
            "steps[2].pose: expected a finite number"),
}


@pytest.mark.parametrize("case", MALFORMED.values(), ids=MALFORMED.keys())
def test_malformed_plan_exits_2_with_one_line(case: tuple[str, str], tmp_path: Path) -> None:
    text, expected = case
    code, out, err = _malformed(tmp_path, text)
    assert code == 2
    assert expected in err and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err + out


SCENARIO = f"""\
name: synthetic-carried
plane: sagittal
object:
  vertices: {SQUARE_TEXT}
  mass: 0.1
environment:
  boundary: [[-0.5, 0], [0.5, 0], [0.5, 1.5], [-0.5, 1.5]]
start: [0, 0.3, 0]
goal: [0, {{goal_y}}, 0]
"""


def test_scenario_option_checks_the_copy(tmp_path: Path) -> None:
    plan = saved(sp.block_carried(), tmp_path)
    good, wrong = tmp_path / "good.yaml", tmp_path / "wrong.yaml"
    good.write_text(SCENARIO.format(goal_y=0.44))
    wrong.write_text(SCENARIO.format(goal_y=0.5))
    assert run(plan, "--scenario", str(good))[0] == 0
    code, _, err = run(plan, "--scenario", str(wrong))
    assert code == 1 and "rule 0 (matches scenario at goal)" in err


def test_bad_scenario_exits_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    code, _, err = run(saved(sp.block_carried(), tmp_path), "--scenario", str(bad))
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_plan_files_are_readable_by_other_tools(tmp_path: Path) -> None:
    """Written atomically through a temporary file, but with a normal file's mode (0644),
    not the temporary file's 0600."""
    import stat

    path = Path(saved(next(iter(sp.ALL_PLANS.values()))(), tmp_path))
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
