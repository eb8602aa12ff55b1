format: vimiqp.scenario/1
name: lift-step-03-rectangle
description: >
  Generated (issue #17), class lift-step:
  rectangle w=0.235 h=0.382 (m). Facts: step_m 0.276, turn_deg 0, headroom_m 0.721.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.1175, -0.191], [0.1175, -0.191], [0.1175, 0.191], [-0.1175, 0.191]]
  mass: 0.1
environment:
  boundary: [[-0.63, 0], [0, 0], [0, 0.276], [0.548, 0.276], [0.548, 0.997], [-0.63, 0.997]]
  obstacles: []
start: [-0.3415, 0.191, 0]
goal: [0.1945, 0.467, 0]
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
