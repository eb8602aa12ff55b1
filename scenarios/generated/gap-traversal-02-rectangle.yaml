format: vimiqp.scenario/1
name: gap-traversal-02-rectangle
description: >
  Generated (issue #17), class gap-traversal:
  rectangle w=0.144 h=0.515 (m). Facts: clearance_m 0.016, gap_m 0.16, stand_height_m 0.515, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[0.072, 0.2575], [-0.072, 0.2575], [-0.072, -0.2575], [0.072, -0.2575]]
  mass: 0.1
environment:
  boundary: [[1.008, 0], [1.008, 0.695], [0.237, 0.695], [0, 0.418], [-0.237, 0.695], [-1.008, 0.695], [-1.008, 0], [-0.237, 0], [0, 0.258], [0.237, 0]]
  obstacles: []
start: [-0.554377, 0.3475, 0]
goal: [0.554377, 0.3475, 0]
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
