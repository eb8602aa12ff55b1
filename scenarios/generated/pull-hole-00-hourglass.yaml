format: vimiqp.scenario/1
name: pull-hole-00-hourglass
description: >
  Generated (issue #17), class pull-hole:
  hourglass w=0.225 h=0.444 waist=0.093 (m). Facts: clearance_m 0.032, depth_m 0.167, out_fraction 0.257, turn_deg -90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.222, 0.1125], [-0.222, -0.1125], [0, -0.0465], [0.222, -0.1125], [0.222, 0.1125], [0, 0.0465]]
  mass: 0.1
environment:
  boundary: [[0.924, 0], [0.924, 0.844], [-0.794, 0.844], [-0.794, 0], [-0.238, 0], [-0.238, -0.167], [0.238, -0.167], [0.238, 0]]
  obstacles: []
start: [0, -0.0545, 0]
goal: [0.6285, 0.222, -90]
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
