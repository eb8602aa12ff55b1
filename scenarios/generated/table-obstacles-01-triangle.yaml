format: vimiqp.scenario/1
name: table-obstacles-01-triangle
description: >
  Generated (issue #17), class table-obstacles:
  triangle a=0.361 b=0.381 (m). Facts: passage_m 0.645, radius_m 0.281062, slit_m 0.038, obstacles 1, turn_deg -30.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.1203333, -0.127], [0.2406667, -0.127], [-0.1203333, 0.254]]
  mass: 0.1
environment:
  boundary: [[-0.917, 0], [0.917, 0], [0.917, 1.374], [-0.917, 1.374]]
  obstacles: [[[-0.066, 0.038], [0.066, 0.038], [0.066, 0.729], [-0.066, 0.729]]]
start: [-0.466562, 0.432, 0]
goal: [0.466562, 0.711, -30]
friction:
  finger: 0.1
  environment: 0.1
  ground: 0.3
fingers:
  count: 2
planner:
  slices: 7
  slice_range: [-90, 90]
  dt: 0.1
  mccormick_segments: 12
  time_limit: 60
