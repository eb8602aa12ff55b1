format: vimiqp.scenario/1
name: push-floor-04-triangle
description: >
  Generated (issue #17), class push-floor:
  triangle a=0.285 b=0.337 (m). Facts: distance_m -0.476, height_m 0.285, ceiling_m 0.8.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.1123333, -0.095], [0.1123333, 0.19], [-0.2246667, -0.095]]
  mass: 0.1
environment:
  boundary: [[-0.585, 0], [0.585, 0], [0.585, 0.8], [-0.585, 0.8]]
  obstacles: []
start: [0.294167, 0.095, 0]
goal: [-0.181833, 0.095, 0]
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
