format: vimiqp.scenario/1
name: pull-hole-02-l
description: >
  Generated (issue #17), class pull-hole:
  L w=0.347 h=0.409 t=0.124 (m). Facts: clearance_m 0.068, depth_m 0.263, out_fraction 0.242, turn_deg -90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.1542191, -0.1232191], [0.1542191, 0.2237809], [0.0302191, 0.2237809], [0.0302191, 0.0007809], [-0.2547809, 0.0007809], [-0.2547809, -0.1232191]]
  mass: 0.1
environment:
  boundary: [[0.905, 0], [0.905, 0.759], [-0.629, 0.759], [-0.629, 0], [-0.2385, 0], [-0.2385, -0.263], [0.2385, -0.263], [0.2385, 0]]
  obstacles: []
start: [0.050281, -0.13978, 0]
goal: [0.471719, 0.15422, -90]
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
