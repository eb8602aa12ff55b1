"""Roadmap stage (paper Sec. IV-A): the graph of convex C-free regions (``graph``) and the
regions' values by value iteration (``values``)."""

from vimiqp.roadmap.graph import Region, Roadmap, Slice, build_roadmap, region_distance
from vimiqp.roadmap.values import (
    RoadmapValues,
    best_region_path,
    edge_value,
    slice_neighbours,
    successors_by_value,
    value_iteration,
)

__all__ = ["Region", "Roadmap", "RoadmapValues", "Slice", "best_region_path", "build_roadmap",
           "edge_value", "region_distance", "slice_neighbours", "successors_by_value",
           "value_iteration"]
