format: vimiqp.scenario/1
name: lift-step-02-hourglass
description: >
  Generated (issue #17), class lift-step:
  hourglass w=0.308 h=0.443 waist=0.17 (m). Facts: step_m 0.296, turn_deg 0, headroom_m 0.83.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.2215, 0.154], [-0.2215, -0.154], [0, -0.085], [0.2215, -0.154], [0.2215, 0.154], [0, 0.085]]
  mass: 0.1
environment:
  boundary: [[-0.739, 0], [0, 0], [0, 0.296], [0.892, 0.296], [0.892, 1.126], [-0.739, 1.126]]
  obstacles: []
start: [-0.3545, 0.154, 0]
goal: [0.4005, 0.45, 0]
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
