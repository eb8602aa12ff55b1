format: vimiqp.scenario/1
name: table-obstacles-03-hexagon
description: >
  Generated (issue #17), class table-obstacles:
  hexagon r=0.112 (m). Facts: passage_m 0.32, radius_m 0.112, slit_m 0.026, obstacles 2, turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.056, 0.0969948], [-0.112, 0], [-0.0559999, -0.0969948], [0.056, -0.0969948], [0.112, 0], [0.0559999, 0.0969948]]
  mass: 0.1
environment:
  boundary: [[-0.7, 0], [0.7, 0], [0.7, 0.742], [-0.7, 0.742]]
  obstacles: [[[-0.3, 0.026], [-0.211, 0.026], [-0.211, 0.422], [-0.3, 0.422]], [[0.214, 0.32], [0.297, 0.32], [0.297, 0.716], [0.214, 0.716]]]
start: [-0.4685, 0.404, 0]
goal: [0.4685, 0.344, 90]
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
