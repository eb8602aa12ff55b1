"""What a search that gave up says (issue #20): which level rejected what, and how often.

``exhausted`` is no proof: the sampling budget (``max_samples`` motions per edge) ran out
on every path of the roadmap. The message says so and names the ways to spend more.
"""

from __future__ import annotations

from collections import Counter


def rejections(failures: Counter[str]) -> str:
    """Every rejection reason with its count, most frequent first ("none" if none)."""
    return ", ".join(f"{k}: {v}" for k, v in _ranked(failures)) or "none"


def exhausted_message(edges: int, samples: int, cto_calls: int, failures: Counter[str],
                      max_samples: int) -> str:
    """The message of an ``exhausted`` plan: level, effort, top rejection, remedies."""
    return (f"exhausted at the {_level(failures)}: no proof that no plan exists; tried "
            f"{edges} edges, {samples} sampled motions (at most {max_samples} per edge) and "
            f"{cto_calls} contact calls, rejected most by {_top(failures)} "
            f"(all: {rejections(failures)}); --max-samples N (more than {max_samples}) or "
            "--explore spend more effort")


def _ranked(failures: Counter[str]) -> list[tuple[str, int]]:
    return sorted(failures.items(), key=lambda kv: (-kv[1], kv[0]))


def _top(failures: Counter[str]) -> str:
    ranked = _ranked(failures)
    return f"{ranked[0][0]} ({ranked[0][1]})" if ranked else "nothing (no motion was sampled)"


def _level(failures: Counter[str]) -> str:
    """The motion level when collisions rejected most, else the contact level."""
    ranked = _ranked(failures)
    if ranked and ranked[0][0] == "collision":
        return "motion level (collisions rejected most sampled motions)"
    return "contact level (the contact optimisation rejected most sampled motions)"


def leg_verdict(last_status: str, k: int, length: int) -> tuple[str, str]:
    """The status and message of a given motion (``plan_contacts``) whose leg ``k``,
    from step ``length``, got no contacts: infeasible when its last contact call
    (ended ``last_status``) proved it so, else exhausted."""
    leg = f"leg {k} (steps {length}..)"
    if last_status == "infeasible":
        return "infeasible", (f"{leg} has no contacts: the contact optimisation proved it "
                              "infeasible, given the contacts fixed before it")
    return "exhausted", (f"{leg}: no contacts found, none proven impossible (the contact "
                         f"optimisation ended {last_status or 'without a solution'})")
