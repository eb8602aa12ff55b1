format: vimiqp.scenario/1
name: push-floor-03-square
description: >
  Generated (issue #17), class push-floor:
  square side=0.284 (m). Facts: distance_m -0.328, height_m 0.284, ceiling_m 0.8.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.142, 0.142], [-0.142, 0.142], [-0.142, -0.142], [0.142, -0.142]]
  mass: 0.1
environment:
  boundary: [[-0.559, 0], [0.559, 0], [0.559, 0.8], [-0.559, 0.8]]
  obstacles: []
start: [0.164, 0.142, 0]
goal: [-0.164, 0.142, 0]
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
