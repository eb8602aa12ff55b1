format: vimiqp.scenario/1
name: table-obstacles-00-square
description: >
  Generated (issue #17), class table-obstacles:
  square side=0.381 (m). Facts: passage_m 0.603, radius_m 0.269408, slit_m 0.032, obstacles 1, turn_deg -90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.1905, 0.1905], [-0.1905, -0.1905], [0.1905, -0.1905], [0.1905, 0.1905]]
  mass: 0.1
environment:
  boundary: [[-0.824, 0], [0.824, 0], [0.824, 1.358], [-0.824, 1.358]]
  obstacles: [[[-0.056, 0.032], [0.056, 0.032], [0.056, 0.755], [-0.056, 0.755]]]
start: [-0.447408, 0.665, 0]
goal: [0.447408, 0.702, -90]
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
