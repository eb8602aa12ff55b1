format: vimiqp.scenario/1
name: pull-hole-01-square
description: >
  Generated (issue #17), class pull-hole:
  square side=0.258 (m). Facts: clearance_m 0.036, depth_m 0.194, out_fraction 0.247, turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.129, 0.129], [-0.129, 0.129], [-0.129, -0.129], [0.129, -0.129]]
  mass: 0.1
environment:
  boundary: [[0.797, 0], [0.797, 0.64], [-0.741, 0.64], [-0.741, 0], [-0.147, 0], [-0.147, -0.194], [0.147, -0.194], [0.147, 0]]
  obstacles: []
start: [0, -0.065, 0]
goal: [0.442, 0.129, 90]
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
