"""Pyomo model of the contact-trajectory optimisation (paper Sec. IV-C).

One builder per constraint family, each headed by the paper's equation. The model
is only built here: solving lives in ``vimiqp.solver`` and decoding in
``vimiqp.contact.decode``.

A finger's contact point on facet f is a_f + s (b_f - a_f) with s in [0, 1]; its
force is fn * n_f + ft * t_f in facet coordinates. Its torque about the centre of
mass c is then (a_f - c) x force + |b_f - a_f| * s * fn: linear but for the single
product s * g, with g = sum_f |b_f - a_f| fn_f, which a piecewise McCormick envelope
replaces (CT2).
"""

from __future__ import annotations

import itertools

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.handles import ModelHandles
from vimiqp.contact.model_envelope import add_envelope, add_exact_from_boundary
from vimiqp.contact.model_free_space import add_free_space
from vimiqp.contact.model_limits import add_finger_limits
from vimiqp.contact.problem import CtoProblem


def build_model(problem: CtoProblem) -> ModelHandles:
    """The full mixed-integer model of ``problem`` (feasibility, or with the cost J), with
    handles on the groups that the solve loops edit."""
    m = pyo.ConcreteModel(name="cto")
    add_finger_variables(m, problem)
    add_finger_contact(m, problem)
    add_sticking(m, problem)
    add_free_space(m, problem)
    add_finger_limits(m, problem)
    add_environment_forces(m, problem)
    add_envelope(m, problem)
    add_exact_from_boundary(m, problem)
    add_dynamics(m, problem)
    add_symmetry_breaking(m, problem)
    add_forbidden_grasps(m, problem)
    if problem.with_cost:
        add_cost(m, problem)
    else:
        m.objective = pyo.Objective(expr=0.0)
    return ModelHandles.of(m)


def add_finger_variables(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """Finger positions p, facet forces (fn, ft), facet binaries T and contact point s."""
    xmin, ymin, xmax, ymax = P.bounds
    m.C = pyo.Set(initialize=range(P.fingers))
    m.F = pyo.Set(initialize=P.facets)
    m.S = pyo.Set(initialize=P.steps)
    m.px = pyo.Var(m.C, m.S, bounds=(xmin, xmax))
    m.py = pyo.Var(m.C, m.S, bounds=(ymin, ymax))
    fn_max, mu = P.max_normal_force, P.mu_finger
    m.fn = pyo.Var(m.C, m.F, m.S, bounds=(0.0, fn_max))
    m.ft = pyo.Var(m.C, m.F, m.S, bounds=(-mu * fn_max, mu * fn_max))
    m.T = pyo.Var(m.C, m.F, m.S, domain=pyo.Binary)
    margin = P.options.facet_margin
    m.s = pyo.Var(m.C, m.S, bounds=(margin, 1.0 - margin))
    m.contact = pyo.Expression(m.C, m.S, rule=lambda m, c, t: sum(m.T[c, f, t] for f in m.F))


def add_finger_contact(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """CT5-CT6: one facet at most; on it the finger lies on the facet and pushes inside
    the friction cone; off contact the force is zero."""
    xmin, ymin, xmax, ymax = P.bounds
    mu, fn_max = P.mu_finger, P.max_normal_force
    m.one_facet = pyo.Constraint(m.C, m.S, rule=lambda m, c, t: m.contact[c, t] <= 1)
    # CT6: fn <= fn_max * T switches the force off; the cone bounds ft by fn.
    m.force_switch = pyo.Constraint(
        m.C, m.F, m.S, rule=lambda m, c, f, t: m.fn[c, f, t] <= fn_max * m.T[c, f, t])
    m.cone_hi = pyo.Constraint(
        m.C, m.F, m.S, rule=lambda m, c, f, t: m.ft[c, f, t] <= mu * m.fn[c, f, t])
    m.cone_lo = pyo.Constraint(
        m.C, m.F, m.S, rule=lambda m, c, f, t: -mu * m.fn[c, f, t] <= m.ft[c, f, t])
    m.on_facet = pyo.ConstraintList()
    for c in m.C:
        for t in m.S:
            for f in m.F:
                # Python floats: numpy scalars times Pyomo variables go through numpy's
                # slow ufunc dispatch (most of the model's build time, measured).
                a, b = P.facet_a[t, f].tolist(), P.facet_b[t, f].tolist()
                for var, k, lo, hi in ((m.px, 0, xmin, xmax), (m.py, 1, ymin, ymax)):
                    big = max(hi - min(a[k], b[k]), max(a[k], b[k]) - lo)
                    gap = var[c, t] - a[k] - m.s[c, t] * (b[k] - a[k])
                    m.on_facet.add(gap <= big * (1 - m.T[c, f, t]))
                    m.on_facet.add(-gap <= big * (1 - m.T[c, f, t]))


def add_sticking(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """Alternating sticking (Sec. III-B.4): a finger in contact at t and t+1 keeps its
    facet and its body-frame point; to move it must leave contact for a step."""
    m.stick = pyo.ConstraintList()
    steps = list(m.S)
    for c in m.C:
        for t, u in zip(steps, steps[1:], strict=False):
            both = 2 - m.contact[c, t] - m.contact[c, u]
            m.stick.add(m.s[c, u] - m.s[c, t] <= both)
            m.stick.add(m.s[c, t] - m.s[c, u] <= both)
            for f in m.F:
                m.stick.add(m.T[c, f, u] >= m.T[c, f, t] + m.contact[c, u] - 1)
        if P.boundary is not None and P.boundary.facet[c] is not None:
            t0, f0 = steps[0], P.boundary.facet[c]
            s0 = P.boundary.s[c]
            for f in m.F:
                if f != f0:
                    m.stick.add(m.T[c, f, t0] == 0)
            m.stick.add(m.s[c, t0] - s0 <= 1 - m.contact[c, t0])
            m.stick.add(s0 - m.s[c, t0] <= 1 - m.contact[c, t0])


def add_environment_forces(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """CT3: each environment contact pushes inside its known cone (or along the single
    edge opposing its slip); traversal ground friction is fixed or bounded."""
    m.E = pyo.Set(initialize=range(len(P.env_contacts)))
    m.u = pyo.Var(m.E, [0, 1], domain=pyo.NonNegativeReals)
    for e, contact in enumerate(P.env_contacts):
        if len(contact.rays) == 1:
            m.u[e, 1].fix(0)
    free = [g for g, gc in enumerate(P.ground) if gc.fixed_force is None]
    m.G = pyo.Set(initialize=free)
    m.gx = pyo.Var(m.G, bounds=lambda m, g: (-P.ground[g].bound, P.ground[g].bound))
    m.gy = pyo.Var(m.G, bounds=lambda m, g: (-P.ground[g].bound, P.ground[g].bound))
    m.ground_disc = pyo.ConstraintList()
    # A regular octagon inscribed in the circle of radius `bound`.
    h = np.cos(np.pi / 8)
    for g in m.G:
        for k in range(8):
            d = (np.cos(k * np.pi / 4), np.sin(k * np.pi / 4))
            m.ground_disc.add(d[0] * m.gx[g] + d[1] * m.gy[g] <= h * P.ground[g].bound)


def add_dynamics(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """CT1-CT2: quasi-dynamic force and torque balance about the centre of mass."""
    normal, tangent = P.facet_normal.tolist(), P.facet_tangent.tolist()  # Python floats
    m.lx = pyo.Expression(m.C, m.S, rule=lambda m, c, t: sum(
        m.fn[c, f, t] * normal[t][f][0] + m.ft[c, f, t] * tangent[t][f][0] for f in m.F))
    m.ly = pyo.Expression(m.C, m.S, rule=lambda m, c, t: sum(
        m.fn[c, f, t] * normal[t][f][1] + m.ft[c, f, t] * tangent[t][f][1] for f in m.F))
    env_by_step: dict[int, list[int]] = {t: [] for t in m.S}
    for e, contact in enumerate(P.env_contacts):
        if contact.step in env_by_step:
            env_by_step[contact.step].append(e)
    ground_by_step: dict[int, list[int]] = {t: [] for t in m.S}
    for g, gc in enumerate(P.ground):
        if gc.step in ground_by_step:
            ground_by_step[gc.step].append(g)
    m.force_x = pyo.Constraint(m.S, rule=lambda m, t: _force(m, P, t, 0, env_by_step[t],
                                                             ground_by_step[t]))
    m.force_y = pyo.Constraint(m.S, rule=lambda m, t: _force(m, P, t, 1, env_by_step[t],
                                                             ground_by_step[t]))
    m.torque = pyo.Constraint(m.S, rule=lambda m, t: _torque(m, P, t, env_by_step[t],
                                                             ground_by_step[t]))


def _env_force(m, P: CtoProblem, e: int, k: int):  # noqa: N803
    rays = P.env_contacts[e].rays
    return sum(m.u[e, r] * rays[r][k] for r in range(len(rays)))


def _ground_force(m, P: CtoProblem, g: int, k: int):  # noqa: N803
    fixed = P.ground[g].fixed_force
    if fixed is not None:
        return fixed[k]
    return m.gx[g] if k == 0 else m.gy[g]


def _force(m, P: CtoProblem, t: int, k: int, envs, grounds):  # noqa: N803
    finger = sum((m.lx if k == 0 else m.ly)[c, t] for c in m.C)
    env = sum(_env_force(m, P, e, k) for e in envs)
    ground = sum(_ground_force(m, P, g, k) for g in grounds)
    inertial = P.mass * (P.acceleration[t, k] - P.gravity[k])
    return finger + env + ground == inertial


def _torque(m, P: CtoProblem, t: int, envs, grounds):  # noqa: N803
    com = P.com[t]
    total = 0
    for c in m.C:
        for f in m.F:
            arm = P.facet_a[t, f] - com
            n, tan = P.facet_normal[t, f], P.facet_tangent[t, f]
            total += _cross(arm, n) * m.fn[c, f, t] + _cross(arm, tan) * m.ft[c, f, t]
        total += sum(m.wk[c, t, k] for k in m.K)
    for e in envs:
        arm = (np.asarray(P.env_contacts[e].point) - com).tolist()
        total += arm[0] * _env_force(m, P, e, 1) - arm[1] * _env_force(m, P, e, 0)
    for g in grounds:
        arm = (np.asarray(P.ground[g].point) - com).tolist()
        total += arm[0] * _ground_force(m, P, g, 1) - arm[1] * _ground_force(m, P, g, 0)
    return total == P.inertia * float(P.angular_acceleration[t])


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def add_symmetry_breaking(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """Identical fingers are interchangeable: order them by their first facet index
    (no contact counts as facet F), so the solver does not explore mirrored schedules."""
    if P.fingers < 2 or P.boundary is not None or P.limits.distinguishes_fingers:
        return  # fingers with their own workspace or side are not interchangeable
    t0 = P.first_step
    nf = len(P.facet_length)

    def rank(c: int):
        return sum(f * m.T[c, f, t0] for f in m.F) + nf * (1 - m.contact[c, t0])

    m.symmetry = pyo.Constraint(range(P.fingers - 1), rule=lambda m, c: rank(c) <= rank(c + 1))


def add_forbidden_grasps(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """No-good cuts on the last step's grasp (a search device, not the paper's model):
    sum_c [finger c holds its facet of G] <= C - 1 for each forbidden grasp G (a facet
    per finger, None: off), and for its permutations where the fingers are
    interchangeable. Every other schedule stays feasible."""
    if not P.forbidden_grasps:
        return
    t = len(P.poses) - 1
    grasps = set(P.forbidden_grasps)
    if not P.limits.distinguishes_fingers:
        grasps |= {tuple(g) for grasp in P.forbidden_grasps
                   for g in itertools.permutations(grasp)}

    def holds(c: int, facet: int | None):
        return 1 - m.contact[c, t] if facet is None else m.T[c, facet, t]

    m.forbidden_grasps = pyo.ConstraintList()
    for grasp in sorted(grasps, key=str):
        m.forbidden_grasps.add(sum(holds(c, f) for c, f in enumerate(grasp)) <= P.fingers - 1)


def add_cost(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """The final call's J (Sec. IV-C): squared finger forces and accelerations minus the
    friction-cone robustness margin beta (Fig. 6). Squares enter through epigraph
    variables eta >= x^2 so that an outer-approximation loop can add tangent cuts."""
    o = P.options
    mu = P.mu_finger
    scale = 1.0 / np.sqrt(1 + mu * mu)  # distance to the cone's edge per unit of slack
    beta_max = P.widest_margin  # the widest cone: full force, no tangent
    m.beta = pyo.Var(m.C, m.S, bounds=(0.0, beta_max))
    m.margin = pyo.ConstraintList()
    for c in m.C:
        for t in m.S:
            for sign in (-1.0, 1.0):
                slack = sum(mu * m.fn[c, f, t] + sign * m.ft[c, f, t] for f in m.F)
                m.margin.add(m.beta[c, t] <= scale * slack)
            _tighten_margin(m, c, t, mu, scale, beta_max)
    terms = _square_terms(m, P)
    m.Q = pyo.Set(initialize=range(len(terms)))
    m.q = pyo.Var(m.Q)
    m.eta = pyo.Var(m.Q, domain=pyo.NonNegativeReals)
    m.q_def = pyo.Constraint(m.Q, rule=lambda m, i: m.q[i] == terms[i][1])
    m.q_weight = {i: terms[i][0] for i in range(len(terms))}
    m.q_indicator = {i: terms[i][2] for i in range(len(terms))}
    m.cuts = pyo.ConstraintList()
    margin = o.weight_margin * sum(m.beta[c, t] for c in m.C for t in m.S)
    m.objective = pyo.Objective(expr=sum(m.q_weight[i] * m.eta[i] for i in m.Q) - margin)
    m.margin_term = pyo.Expression(expr=margin)


def _tighten_margin(m: pyo.ConcreteModel, c: int, t: int, mu: float, scale: float,
                    beta_max: float) -> None:
    """Valid for every integer schedule, and what makes the master's bound useful: in the
    relaxation a finger half on two opposite facets could push on both, its forces
    cancelling, and collect a margin for nothing (seen: a bound of 1.2 under a cost of 25).
    The margin is zero off contact and is measured on the touched facet's own cone."""
    m.margin.add(m.beta[c, t] <= beta_max * m.contact[c, t])
    for f in m.F:
        for sign in (-1.0, 1.0):
            slack = mu * m.fn[c, f, t] + sign * m.ft[c, f, t]
            m.margin.add(m.beta[c, t] <= scale * slack + beta_max * (1 - m.T[c, f, t]))


def _square_terms(m: pyo.ConcreteModel, P: CtoProblem  # noqa: N803
                  ) -> list[tuple[float, object, object]]:
    """(weight, linear expression, indicator) triples whose weighted squares make up J.

    A finger's squared force is written per facet, fn^2 + ft^2 of each facet's own
    components: the same number for every integer schedule (one facet carries the
    force, and n, t are orthonormal), but in the relaxation a finger half on two facets
    no longer pushes on both for free, and the facet's binary is the indicator of a
    perspective cut (the term is zero when the facet is not touched)."""
    o = P.options
    terms: list[tuple[float, object, object]] = []
    for c in m.C:
        for t in m.S:
            for f in m.F:
                terms.append((o.weight_force, m.fn[c, f, t], m.T[c, f, t]))
                terms.append((o.weight_force, m.ft[c, f, t], m.T[c, f, t]))
            back = [_position(m, P, c, t - k) for k in (1, 2)]
            if any(b is None for b in back):
                continue
            for axis in (0, 1):
                acc = (_position(m, P, c, t)[axis] - 2 * back[0][axis]
                       + back[1][axis]) / P.dt**2
                terms.append((o.weight_acceleration, acc, None))
    return terms


def _position(m, P: CtoProblem, c: int, t: int):  # noqa: N803
    if t >= P.first_step:
        return (m.px[c, t], m.py[c, t])
    if P.boundary is None or t < P.first_step - 2:
        return None
    pts = P.boundary.positions if t == P.first_step - 1 else P.boundary.positions_before
    return (float(pts[c][0]), float(pts[c][1]))
