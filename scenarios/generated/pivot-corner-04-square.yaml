format: vimiqp.scenario/1
name: pivot-corner-04-square
description: >
  Generated (issue #17), class pivot-corner:
  square side=0.372 (m). Facts: turn_deg 90, pivot_reach_m 0.526087, ceiling_m 0.769.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.186, 0.186], [-0.186, 0.186], [-0.186, -0.186], [0.186, -0.186]]
  mass: 0.1
environment:
  boundary: [[-0.77, 0], [0.768, 0], [0.768, 0.769], [-0.77, 0.769]]
  obstacles: []
start: [0.185, 0.186, 0]
goal: [-0.187, 0.186, 90]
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
