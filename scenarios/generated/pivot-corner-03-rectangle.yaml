format: vimiqp.scenario/1
name: pivot-corner-03-rectangle
description: >
  Generated (issue #17), class pivot-corner:
  rectangle w=0.159 h=0.566 (m). Facts: turn_deg -90, pivot_reach_m 0.587909, ceiling_m 0.757.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.0795, -0.283], [0.0795, -0.283], [0.0795, 0.283], [-0.0795, 0.283]]
  mass: 0.1
environment:
  boundary: [[-0.671, 0], [0.842, 0], [0.842, 0.757], [-0.671, 0.757]]
  obstacles: []
start: [0.006, 0.283, 0]
goal: [0.3685, 0.0795, -90]
friction:
  finger: 0.1
  environment: 0.1
fingers:
  count: 2
planner:
  slices: 7
  slice_range: [-90, 90]
  dt: 0.1
  mccormick_segments: 12
  time_limit: 60
