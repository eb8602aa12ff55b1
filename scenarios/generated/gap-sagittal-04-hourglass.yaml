format: vimiqp.scenario/1
name: gap-sagittal-04-hourglass
description: >
  Generated (issue #17), class gap-sagittal:
  hourglass w=0.24 h=0.475 waist=0.165 (m). Facts: clearance_m 0.026, gap_m 0.266, stand_height_m 0.475, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.12, 0.2375], [-0.12, 0.2375], [-0.0825, 0], [-0.12, -0.2375], [0.12, -0.2375], [0.0825, 0]]
  mass: 0.1
environment:
  boundary: [[0.906, 0], [0.906, 0.715], [0.227, 0.715], [0, 0.494], [-0.227, 0.715], [-0.906, 0.715], [-0.906, 0], [-0.227, 0], [0, 0.228], [0.227, 0]]
  obstacles: []
start: [-0.543094, 0.2375, 0]
goal: [0.543094, 0.2375, 0]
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
