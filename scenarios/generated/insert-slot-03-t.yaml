format: vimiqp.scenario/1
name: insert-slot-03-t
description: >
  Generated (issue #17), class insert-slot:
  T bar=0.416 bar_t=0.141 stem_w=0.138 stem_h=0.386 (m). Facts: clearance_m 0.02, slot_m 0.547, sill_m 0.41, inserted_fraction 0.754, turn_deg 0.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.208, -0.1959], [0.208, -0.1959], [0.208, -0.0549], [0.069, -0.0549], [0.069, 0.3311], [-0.069, 0.3311], [-0.069, -0.0549], [-0.208, -0.0549]]
  mass: 0.1
environment:
  boundary: [[-0.776, 0], [0, 0], [0, 0.41], [0.471, 0.41], [0.471, 0.957], [0, 0.957], [0, 1.11], [-0.776, 1.11]]
  obstacles: []
start: [-0.354, 0.1959, 0]
goal: [0.105664, 0.6059, 0]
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
