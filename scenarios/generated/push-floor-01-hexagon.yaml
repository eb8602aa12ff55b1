format: vimiqp.scenario/1
name: push-floor-01-hexagon
description: >
  Generated (issue #17), class push-floor:
  hexagon r=0.191 (m). Facts: distance_m -0.291, height_m 0.330822, ceiling_m 0.8.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.0955, -0.1654109], [0.191, 0], [0.0955001, 0.1654109], [-0.0955, 0.1654109], [-0.191, 0], [-0.0955001, -0.1654109]]
  mass: 0.1
environment:
  boundary: [[-0.571, 0], [0.571, 0], [0.571, 0.8], [-0.571, 0.8]]
  obstacles: []
start: [0.1455, 0.165411, 0]
goal: [-0.1455, 0.165411, 0]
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
