format: vimiqp.scenario/1
name: gap-sagittal-03-l
description: >
  Generated (issue #17), class gap-sagittal:
  L w=0.378 h=0.461 t=0.133 (m). Facts: clearance_m 0.015, gap_m 0.393, stand_height_m 0.461, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.1320878, -0.1735878], [0.2459122, -0.1735878], [0.2459122, -0.0405878], [0.0009122, -0.0405878], [0.0009122, 0.2874122], [-0.1320878, 0.2874122]]
  mass: 0.1
environment:
  boundary: [[1.101, 0], [1.101, 0.949], [0.272, 0.949], [0, 0.727], [-0.272, 0.949], [-1.101, 0.949], [-1.101, 0], [-0.272, 0], [0, 0.334], [0.272, 0]]
  obstacles: []
start: [-0.695224, 0.173588, 0]
goal: [0.581399, 0.173588, 0]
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
