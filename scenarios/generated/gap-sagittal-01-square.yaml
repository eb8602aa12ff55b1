format: vimiqp.scenario/1
name: gap-sagittal-01-square
description: >
  Generated (issue #17), class gap-sagittal:
  square side=0.32 (m). Facts: clearance_m 0.023, gap_m 0.343, stand_height_m 0.32, pass_turn_deg 0.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.16, 0.16], [-0.16, -0.16], [0.16, -0.16], [0.16, 0.16]]
  mass: 0.1
environment:
  boundary: [[0.893, 0], [0.893, 0.898], [0.248, 0.898], [0, 0.608], [-0.248, 0.898], [-0.893, 0.898], [-0.893, 0], [-0.248, 0], [0, 0.265], [0.248, 0]]
  obstacles: []
start: [-0.524274, 0.16, 0]
goal: [0.524274, 0.16, 0]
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
