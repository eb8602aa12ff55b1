"""The contact-trajectory optimisation (paper Sec. IV-C) on small hand-made trajectories.

Every test checks physics recomputed here from the decoded arrays (exact cross products,
not the model's McCormick envelope): force and torque balances, which contacts carry
force and which way, and statuses that follow from geometry (a finger cannot pull).
Scenes: a 0.2 m square of 0.1 kg, friction 0.1, 2 fingers of at most 10 N, dt = 0.1 s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.scenes import lift as _lift
from tests.scenes import pivot as _pivot
from tests.scenes import square_scenario as _scenario
from vimiqp.contact import CtoProblem, CtoResult, FingerBoundary, build_problem, solve_cto
from vimiqp.contact.decode import ContactSolution
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Environment, Scenario

# A slot exactly as wide as the square: with the 2 mm finger clearance only its top facet
# can be touched while it is inside; the slot floor is y = 0, its walls x = +-0.1.
SLOT = Environment(boundary=((-0.1, 0.0), (0.1, 0.0), (0.1, 0.3), (1.0, 0.3), (1.0, 1.0),
                             (-1.0, 1.0), (-1.0, 0.3), (-0.1, 0.3)))
TIME_LIMIT = 60.0


def _solve(scenario: Scenario, poses: np.ndarray, with_cost: bool = False, **options: object
           ) -> tuple[CtoProblem, CtoResult]:
    opts = PlannerOptions().with_overrides(**options)
    problem = build_problem(scenario, poses, opts, with_cost=with_cost)
    return problem, solve_cto(problem, TIME_LIMIT)


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _wrenches(P: CtoProblem, sol: ContactSolution, i: int) -> tuple[np.ndarray, float]:  # noqa: N803
    """Total force (N) and torque about the com (N m) on the object at window index i."""
    t = P.first_step + i
    com = P.com[t]
    force, torque = np.zeros(2), 0.0
    for c in range(P.fingers):
        force += sol.forces[c, i]
        torque += _cross(sol.positions[c, i] - com, sol.forces[c, i])
    for e, contact in enumerate(P.env_contacts):
        if contact.step == t:
            force += sol.env_forces[e]
            torque += _cross(np.asarray(contact.point) - com, sol.env_forces[e])
    for g, ground in enumerate(P.ground):  # table friction (traversal plane only)
        if ground.step == t:
            force += sol.ground_forces[g]
            torque += _cross(np.asarray(ground.point) - com, sol.ground_forces[g])
    return force, torque


def _assert_balanced(P: CtoProblem, sol: ContactSolution, tol: float = 1e-6) -> None:  # noqa: N803
    """Newton-Euler at every step: sum F = m (a - g), sum tau = I alpha (exact products)."""
    for i, t in enumerate(P.steps):
        force, torque = _wrenches(P, sol, i)
        assert force == pytest.approx(P.mass * (P.acceleration[t] - P.gravity), abs=tol)
        assert torque == pytest.approx(P.inertia * P.angular_acceleration[t], abs=tol)


@pytest.fixture(scope="module")
def pivot() -> tuple[CtoProblem, CtoResult]:
    return _solve(_scenario(), _pivot())


def test_resting_block_is_held_by_the_floor_alone() -> None:
    P, r = _solve(_scenario(), np.tile([0.0, 0.1, 0.0], (5, 1)))
    assert r.status == "feasible" and r.solution is not None
    assert np.abs(r.solution.forces).max() < 1e-9  # no finger force is needed
    for t in P.steps:
        floor = [e for e, c in enumerate(P.env_contacts) if c.step == t]
        assert {P.env_contacts[e].point[1] for e in floor} == {0.0}  # only floor contacts
        total = r.solution.env_forces[floor].sum(axis=0)
        assert total == pytest.approx([0.0, 0.1 * 9.81], abs=1e-6)
    _assert_balanced(P, r.solution)


def test_carried_block_fingers_balance_weight_and_inertia() -> None:
    P, r = _solve(_scenario(), _lift(6))
    assert r.status == "feasible" and r.solution is not None
    assert P.env_contacts == ()  # in the air: the fingers do everything
    assert P.acceleration[1, 1] == pytest.approx(1.5)  # from rest: 1.5 cm in 0.1 s
    for i, t in enumerate(P.steps):
        total = r.solution.forces[:, i].sum(axis=0)
        assert total == pytest.approx(P.mass * (P.acceleration[t] - P.gravity), abs=1e-6)
    assert (r.solution.facets >= 0).any(axis=0).all()  # someone holds it at every step
    _assert_balanced(P, r.solution)


def test_block_heavier_than_the_fingers_can_lift_is_infeasible() -> None:
    # 2.5 kg weighs 24.5 N > 2 fingers x 10 N, so even the one-piece relaxation is empty.
    P, r = _solve(_scenario(mass=2.5), _lift(6))
    assert 2 * 10.0 < P.mass * 9.81
    assert r.status == "infeasible" and r.solution is None
    print(f"heavy block: infeasible in {r.build_time + r.solve_time:.3f} s")


@pytest.mark.slow
def test_pivot_leans_on_the_corner_and_pushes_above_it(pivot) -> None:  # type: ignore[no-untyped-def]
    P, r = pivot
    assert r.status == "feasible" and r.solution is not None
    sol = r.solution
    for i, t in enumerate(P.steps):
        corner = [e for e, c in enumerate(P.env_contacts)
                  if c.step == t and np.allclose(c.point, (-0.1, 0.0), atol=1e-9)]
        assert len(corner) == 1, f"step {t}: the pivot corner must be in contact"
        assert sol.env_forces[corner[0]][1] > 0.1  # it carries a good part of the weight
        if t == 0:
            continue  # still flat on the floor: both bottom corners may hold it
        touching = np.flatnonzero(sol.facets[:, i] >= 0)
        assert touching.size > 0, f"step {t}: a finger must turn the block"
        assert all(sol.facets[c, i] != 0 for c in touching)  # not the bottom facet
        # One pushes on the upper half (the lever arm that tips it), another may hold the
        # corner from sliding.
        assert max(sol.positions[c, i, 1] for c in touching) > 0.1
    _assert_balanced(P, sol)


@pytest.mark.slow
def test_polished_solution_has_exact_torques(pivot) -> None:  # type: ignore[no-untyped-def]
    _, r = pivot
    assert r.polished
    assert r.envelope_torque_residual is not None and r.envelope_torque_residual >= 0
    assert r.torque_residual is not None and r.torque_residual < 1e-6
    assert r.force_residual is not None and r.force_residual < 1e-6


@pytest.mark.slow
def test_envelope_torque_error_shrinks_with_more_pieces() -> None:
    """Without the polish the decoded torque error is bounded by the McCormick gap
    (piece width) x g_max / 4 per finger, and 24 pieces beat 2."""
    residual = {}
    for pieces in (2, 24):
        P, r = _solve(_scenario(), _pivot(), exact_polish=False, mccormick_segments=pieces)
        assert r.status == "feasible" and not r.polished
        assert r.torque_residual == r.envelope_torque_residual
        width = (1 - 2 * P.options.facet_margin) / pieces
        g_max = float(P.facet_length.max()) * P.max_normal_force
        assert r.envelope_torque_residual <= P.fingers * width * g_max / 4 + 1e-9
        residual[pieces] = r.envelope_torque_residual
    assert residual[24] < residual[2]


@pytest.mark.slow
def test_a_finger_cannot_pull_the_block_out_of_a_slot() -> None:
    """Traversal plane: only the top facet is reachable, so out of the slot (+y) would
    need a pull; the same motion reversed, into the slot, is a push on the top facet."""
    scenario = _scenario(SLOT, plane="traversal")
    out = _lift(6, y0=0.1, dy=0.01)
    _, r = _solve(scenario, out)
    assert r.status == "infeasible"
    P, r = _solve(scenario, out[::-1].copy())
    assert r.status == "feasible" and r.solution is not None
    sol = r.solution
    assert set(sol.facets[sol.facets >= 0].tolist()) == {2}  # only ever the top facet
    assert (sol.forces[:, 1:, 1].sum(axis=0) < 0).all()  # pushing down at every move
    _assert_balanced(P, sol)


@pytest.mark.slow
def test_sagittal_slot_lift_is_infeasible_but_resting_is_not() -> None:
    scenario = _scenario(SLOT)
    out = _lift(6, y0=0.1, dy=0.01)
    assert _solve(scenario, out)[1].status == "infeasible"
    assert _solve(scenario, np.tile(out[0], (6, 1)))[1].status == "feasible"


def _cost_of(P: CtoProblem, sol: ContactSolution) -> float:  # noqa: N803
    """J of Sec. IV-C from decoded arrays: w_f |F|^2 + w_a |p''|^2 - w_m beta, with the
    best margin beta the forces allow (distance to the cone's edge)."""
    o, mu = P.options, P.mu_finger
    J = o.weight_force * float(np.sum(sol.forces**2))  # noqa: N806
    acc = (sol.positions[:, 2:] - 2 * sol.positions[:, 1:-1] + sol.positions[:, :-2]) / P.dt**2
    J += o.weight_acceleration * float(np.sum(acc**2))  # noqa: N806
    for c in range(P.fingers):
        for i, t in enumerate(P.steps):
            f = sol.facets[c, i]
            if f < 0:
                continue
            fn = sol.forces[c, i] @ P.facet_normal[t, f]
            ft = sol.forces[c, i] @ P.facet_tangent[t, f]
            beta = min(max((mu * fn - abs(ft)) / math.sqrt(1 + mu * mu), 0.0),
                       P.max_normal_force)
            J -= o.weight_margin * beta  # noqa: N806
    return J


@pytest.mark.slow
def test_final_cost_solve_is_optimal_and_no_worse_than_feasibility() -> None:
    """A 20-step lift: proven within the 1e-3 gap (the best is both fingers under the
    square, sharing its weight; measured 5 s). The 20-step carry of the peg is not
    proven yet (gap 0.11), see docs/performance.md."""
    poses = _lift(20, dy=0.01)
    P0, feasible = _solve(_scenario(), poses)
    P, best = _solve(_scenario(), poses, with_cost=True)
    assert feasible.solution is not None and best.solution is not None
    assert best.status == "feasible" and best.polished
    assert best.gap is not None and best.gap <= 1e-3
    assert best.objective == pytest.approx(_cost_of(P, best.solution), abs=1e-6)
    assert best.objective <= _cost_of(P0, feasible.solution) + 1e-6
    _assert_balanced(P, best.solution)


@pytest.mark.slow
def test_final_cost_of_a_20_step_pivot_is_proven() -> None:
    """The pivot against the floor: floor forces, friction and regrasps all trade against
    the fingers' forces. Proven within the 1e-3 gap (measured 29 s before issue #13's
    finger sweeps, which may solve it again; limit 600 s so that a slower or loaded
    machine does not turn the deterministic search into a time-out: at a load of 5 it
    took more than 120 s)."""
    P = build_problem(_scenario(), _pivot(20, 30.0), PlannerOptions(), with_cost=True)
    best = solve_cto(P, 600.0)
    assert best.status == "feasible" and best.solution is not None and best.polished
    assert best.gap is not None and best.gap <= 1e-3
    assert best.lower_bound is not None and best.lower_bound <= best.objective
    assert best.objective == pytest.approx(_cost_of(P, best.solution), abs=1e-6)
    _assert_balanced(P, best.solution)


@pytest.mark.slow
def test_incremental_window_keeps_sticking_fingers_in_place() -> None:
    poses = _lift(20, dy=0.01)
    scenario = _scenario()
    P1, first = _solve(scenario, poses[:10])
    assert first.status == "feasible" and first.solution is not None
    sol = first.solution
    boundary = FingerBoundary(
        positions=sol.positions[:, 9].copy(), positions_before=sol.positions[:, 8].copy(),
        facet=tuple(int(f) if f >= 0 else None for f in sol.facets[:, 9]),
        s=tuple(float(v) for v in sol.s[:, 9]))
    P2 = build_problem(scenario, poses, PlannerOptions(), first_step=10, boundary=boundary)
    second = solve_cto(P2, TIME_LIMIT)
    assert second.status == "feasible" and second.solution is not None
    nxt = second.solution
    _assert_balanced(P2, nxt)
    kept = 0
    for c in range(P2.fingers):
        if sol.facets[c, 9] < 0 or nxt.facets[c, 0] < 0:
            continue
        kept += 1
        assert nxt.facets[c, 0] == sol.facets[c, 9]
        assert nxt.s[c, 0] == pytest.approx(sol.s[c, 9], abs=1e-6)
        assert _body_point(poses[10], nxt.positions[c, 0]) == pytest.approx(
            _body_point(poses[9], sol.positions[c, 9]), abs=1e-6)
    assert kept >= 1, "no finger stayed in contact across the boundary"


def _body_point(pose: np.ndarray, world: np.ndarray) -> np.ndarray:
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    d = world - (x, y)
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
