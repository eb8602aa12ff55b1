# 'friction' misspelt: unknown keys are errors
name: tiny
plane: sagittal
object:
  vertices: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]
environment:
  boundary: [[-1, 0], [1, 0], [1, 1], [-1, 1]]
start: [0, 0.1, 0]
goal: [0.5, 0.1, 0]
fricton:
  finger: 0.1
