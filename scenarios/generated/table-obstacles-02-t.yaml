format: vimiqp.scenario/1
name: table-obstacles-02-t
description: >
  Generated (issue #17), class table-obstacles:
  T bar=0.381 bar_t=0.127 stem_w=0.133 stem_h=0.275 (m). Facts: passage_m 0.634, radius_m 0.2606, slit_m 0.026, obstacles 2, turn_deg -60.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.1905, -0.1500278], [0.1905, -0.1500278], [0.1905, -0.0230278], [0.0665, -0.0230278], [0.0665, 0.2519722], [-0.0665, 0.2519722], [-0.0665, -0.0230278], [-0.1905, -0.0230278]]
  mass: 0.1
environment:
  boundary: [[-1.292, 0], [1.292, 0], [1.292, 1.297], [-1.292, 1.297]]
  obstacles: [[[-0.478, 0.026], [-0.358, 0.026], [-0.358, 0.663], [-0.478, 0.663]], [[0.364, 0.634], [0.472, 0.634], [0.472, 1.271], [0.364, 1.271]]]
start: [-0.9192, 0.307, 0]
goal: [0.9192, 0.552, -60]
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
