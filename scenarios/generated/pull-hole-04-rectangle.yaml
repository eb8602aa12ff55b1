format: vimiqp.scenario/1
name: pull-hole-04-rectangle
description: >
  Generated (issue #17), class pull-hole:
  rectangle w=0.238 h=0.36 (m). Facts: clearance_m 0.057, depth_m 0.241, out_fraction 0.33, turn_deg 0.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.119, 0.18], [-0.119, 0.18], [-0.119, -0.18], [0.119, -0.18]]
  mass: 0.1
environment:
  boundary: [[0.702, 0], [0.702, 0.706], [-0.713, 0.706], [-0.713, 0], [-0.1475, 0], [-0.1475, -0.241], [0.1475, -0.241], [0.1475, 0]]
  obstacles: []
start: [0, -0.061, 0]
goal: [0.4105, 0.18, 0]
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
