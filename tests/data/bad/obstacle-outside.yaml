# the obstacle sticks out of the box
name: tiny
plane: sagittal
object:
  vertices: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]
environment:
  boundary: [[-1, 0], [1, 0], [1, 1], [-1, 1]]
  obstacles:
    - [[0.8, 0.4], [1.2, 0.4], [1.2, 0.6], [0.8, 0.6]]
start: [0, 0.1, 0]
goal: [0.5, 0.1, 0]
