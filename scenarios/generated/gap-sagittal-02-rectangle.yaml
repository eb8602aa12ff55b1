format: vimiqp.scenario/1
name: gap-sagittal-02-rectangle
description: >
  Generated (issue #17), class gap-sagittal:
  rectangle w=0.201 h=0.394 (m). Facts: clearance_m 0.036, gap_m 0.237, stand_height_m 0.394, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.1005, 0.197], [-0.1005, 0.197], [-0.1005, -0.197], [0.1005, -0.197]]
  mass: 0.1
environment:
  boundary: [[0.906, 0], [0.906, 0.821], [0.281, 0.821], [0, 0.446], [-0.281, 0.821], [-0.906, 0.821], [-0.906, 0], [-0.281, 0], [0, 0.209], [0.281, 0]]
  obstacles: []
start: [-0.552154, 0.197, 0]
goal: [0.552154, 0.197, 0]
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
