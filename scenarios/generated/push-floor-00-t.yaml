format: vimiqp.scenario/1
name: push-floor-00-t
description: >
  Generated (issue #17), class push-floor:
  T bar=0.512 bar_t=0.103 stem_w=0.149 stem_h=0.267 (m). Facts: distance_m -0.488, height_m 0.37, ceiling_m 0.8.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.256, 0.1310497], [-0.256, 0.1310497], [-0.256, 0.0280497], [-0.0745, 0.0280497], [-0.0745, -0.2389503], [0.0745, -0.2389503], [0.0745, 0.0280497], [0.256, 0.0280497]]
  mass: 0.1
environment:
  boundary: [[-0.618, 0], [0.618, 0], [0.618, 0.8], [-0.618, 0.8]]
  obstacles: []
start: [0.244, 0.238951, 0]
goal: [-0.244, 0.238951, 0]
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
