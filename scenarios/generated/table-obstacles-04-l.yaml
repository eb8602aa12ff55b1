format: vimiqp.scenario/1
name: table-obstacles-04-l
description: >
  Generated (issue #17), class table-obstacles:
  L w=0.277 h=0.532 t=0.109 (m). Facts: passage_m 0.789, radius_m 0.328712, slit_m 0.021, obstacles 2, turn_deg 45.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.1676, 0.1609], [-0.2699, -0.0965], [-0.1686, -0.1367], [-0.1066, 0.0194], [0.2866, -0.1367], [0.3268, -0.0354]]
  mass: 0.1
environment:
  boundary: [[-1.532, 0], [1.532, 0], [1.532, 1.741], [-1.532, 1.741]]
  obstacles: [[[-0.527, 0.021], [-0.466, 0.021], [-0.466, 0.952], [-0.527, 0.952]], [[0.425, 0.789], [0.568, 0.789], [0.568, 1.72], [0.425, 1.72]]]
start: [-1.085923, 0.597, 0]
goal: [1.085923, 0.601, 45]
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
