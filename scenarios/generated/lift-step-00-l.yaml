format: vimiqp.scenario/1
name: lift-step-00-l
description: >
  Generated (issue #17), class lift-step:
  L w=0.355 h=0.399 t=0.109 (m). Facts: step_m 0.29, turn_deg 0, headroom_m 0.854.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.1221977, -0.1441977], [0.2328023, -0.1441977], [0.2328023, -0.0351977], [-0.0131977, -0.0351977], [-0.0131977, 0.2548023], [-0.1221977, 0.2548023]]
  mass: 0.1
environment:
  boundary: [[-0.684, 0], [0, 0], [0, 0.29], [0.676, 0.29], [0.676, 1.144], [-0.684, 1.144]]
  obstacles: []
start: [-0.389802, 0.144198, 0]
goal: [0.173198, 0.434198, 0]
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
