format: vimiqp.scenario/1
name: table-obstacles-04-l
description: >
  Generated (issue #17), class table-obstacles:
  L w=0.277 h=0.532 t=0.109 (m). Facts: passage_m 0.789, radius_m 0.328687, slit_m 0.021, obstacles 2, turn_deg 45.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.1676541, 0.1609927], [-0.2698994, -0.0964464], [-0.1685967, -0.1366801], [-0.1065851, 0.0194563], [0.286544, -0.1366801], [0.3267777, -0.0353773]]
  mass: 0.1
environment:
  boundary: [[-1.532, 0], [1.532, 0], [1.532, 1.741], [-1.532, 1.741]]
  obstacles: [[[-0.527, 0.021], [-0.466, 0.021], [-0.466, 0.952], [-0.527, 0.952]], [[0.425, 0.789], [0.568, 0.789], [0.568, 1.72], [0.425, 1.72]]]
start: [-1.085874, 0.597, 0]
goal: [1.085874, 0.601, 45]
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
