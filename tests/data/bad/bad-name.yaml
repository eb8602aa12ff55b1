# names are [a-z0-9-]+
name: Tiny_Box
plane: sagittal
object:
  vertices: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]
environment:
  boundary: [[-1, 0], [1, 0], [1, 1], [-1, 1]]
start: [0, 0.1, 0]
goal: [0.5, 0.1, 0]
