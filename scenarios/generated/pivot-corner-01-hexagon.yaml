format: vimiqp.scenario/1
name: pivot-corner-01-hexagon
description: >
  Generated (issue #17), class pivot-corner:
  hexagon r=0.143 (m). Facts: turn_deg 59.999993, pivot_reach_m 0.286, ceiling_m 0.51.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.0715, -0.1238416], [0.143, 0], [0.0715, 0.1238416], [-0.0715, 0.1238416], [-0.143, 0], [-0.0715, -0.1238416]]
  mass: 0.1
environment:
  boundary: [[-0.446, 0], [0.573, 0], [0.573, 0.51], [-0.446, 0.51]]
  obstacles: []
start: [0.135, 0.123842, 0]
goal: [-0.008, 0.123842, 59.999993]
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
