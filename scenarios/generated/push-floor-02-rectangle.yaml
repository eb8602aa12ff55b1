format: vimiqp.scenario/1
name: push-floor-02-rectangle
description: >
  Generated (issue #17), class push-floor:
  rectangle w=0.141 h=0.483 (m). Facts: distance_m 0.413, height_m 0.483, ceiling_m 0.8.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.0705, -0.2415], [0.0705, -0.2415], [0.0705, 0.2415], [-0.0705, 0.2415]]
  mass: 0.1
environment:
  boundary: [[-0.506, 0], [0.506, 0], [0.506, 0.8], [-0.506, 0.8]]
  obstacles: []
start: [-0.2065, 0.2415, 0]
goal: [0.2065, 0.2415, 0]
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
