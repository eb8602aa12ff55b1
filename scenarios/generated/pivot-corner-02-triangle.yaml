format: vimiqp.scenario/1
name: pivot-corner-02-triangle
description: >
  Generated (issue #17), class pivot-corner:
  triangle a=0.253 b=0.361 (m). Facts: turn_deg 90, pivot_reach_m 0.361, ceiling_m 0.468.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.0843333, -0.1203333], [0.1686667, -0.1203333], [-0.0843333, 0.2406667]]
  mass: 0.1
environment:
  boundary: [[-0.774, 0], [0.162, 0], [0.162, 0.468], [-0.774, 0.468]]
  obstacles: []
start: [-0.221167, 0.120334, 0]
goal: [-0.425834, 0.084334, 90]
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
