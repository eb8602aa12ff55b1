format: vimiqp.scenario/1
name: pull-hole-03-hexagon
description: >
  Generated (issue #17), class pull-hole:
  hexagon r=0.11 (m). Facts: clearance_m 0.027, depth_m 0.123, out_fraction 0.353, turn_deg -60.000001.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.055, -0.0952628], [0.11, 0], [0.055, 0.0952628], [-0.055, 0.0952628], [-0.11, 0], [-0.055, -0.0952628]]
  mass: 0.1
environment:
  boundary: [[0.776, 0], [0.776, 0.454], [-0.625, 0.454], [-0.625, 0], [-0.1235, 0], [-0.1235, -0.123], [0.1235, -0.123], [0.1235, 0]]
  obstacles: []
start: [0, -0.027737, 0]
goal: [0.3685, 0.095263, -60.000001]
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
