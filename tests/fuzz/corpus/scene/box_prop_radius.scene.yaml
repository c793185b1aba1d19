version: 1
objects:
  p: {kind: prop, shape: box, size: [1, 1, 1], radius: 0.2, position: [0, 1, 0]}
