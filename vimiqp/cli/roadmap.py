"""``vimiqp roadmap FILE``: build the high-level roadmap and its values, draw it, report it."""

from __future__ import annotations

import json
import math
from typing import Any

import click

from vimiqp.cli.common import EXIT_NO_PLAN, fail, output_dir, reports_errors
from vimiqp.roadmap import Roadmap, RoadmapValues, best_region_path, build_roadmap, value_iteration
from vimiqp.scenario.reader import load_scenario


@click.command("roadmap")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print the summary as one JSON object.")
@click.option("--out", default=None, help="Output folder (default: outputs); writes OUT/NAME/.")
@reports_errors
def roadmap(file: str, as_json: bool, out: str | None) -> None:
    """Build the roadmap of the scenario FILE, print its size and best region path, and
    write OUT/NAME/roadmap.png. Exit 1 if the start cannot reach the goal, 2 on bad input."""
    scenario = load_scenario(file)
    graph = build_roadmap(scenario, scenario.planner)
    values = value_iteration(graph)
    folder = output_dir(out, scenario.name, ("roadmap.png",))
    from vimiqp.render.roadmap import draw_roadmap  # matplotlib: ~1.4 s, only when drawing

    picture = draw_roadmap(scenario, graph, values, folder / "roadmap.png")
    summary = _summary(scenario.name, graph, values) | {"picture": str(picture)}
    click.echo(json.dumps(summary, indent=2) if as_json else _text(summary))
    if not values.reachable:
        fail(f"{scenario.name}: goal unreachable: {values.message}", EXIT_NO_PLAN)


def _summary(name: str, graph: Roadmap, values: RoadmapValues) -> dict[str, Any]:
    path = best_region_path(graph, values)
    start_value = float(values.node_value[graph.start_region])
    return {
        "scenario": name,
        "slices": len(graph.slices),
        "slice_angles_deg": [round(math.degrees(s.theta), 6) for s in graph.slices],
        "regions": len(graph.regions),
        "edges": len(graph.edges),
        "value_iterations": values.iterations,
        "reachable": values.reachable,
        "start_region": graph.start_region,
        "goal_region": graph.goal_region,
        "best_region_path": list(path),
        "best_region_path_slices_deg": [round(math.degrees(graph.regions[i].theta), 6)
                                        for i in path],
        "path_regions": len(path),
        "path_distance_m": start_value if math.isfinite(start_value) else None,
        "rotation_scale_m_per_rad": graph.rotation_scale,
        "message": values.message,
    }


def _text(s: dict[str, Any]) -> str:
    lines = [
        f"{s['scenario']}: {s['slices']} slices, {s['regions']} regions, {s['edges']} edges, "
        f"{s['value_iterations']} value iterations",
    ]
    if s["reachable"]:
        steps = " -> ".join(f"{i}@{d:g}" for i, d in zip(s["best_region_path"],
                                                         s["best_region_path_slices_deg"],
                                                         strict=True))
        lines.append(f"best region path ({s['path_regions']} regions, "
                     f"{s['path_distance_m']:.4f} m): {steps}")
    else:
        lines.append("goal unreachable from the start")
    lines.append(f"picture: {s['picture']}")
    return "\n".join(lines)
