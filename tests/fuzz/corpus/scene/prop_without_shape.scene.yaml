version: 1
objects:
  p: {kind: prop, position: [0, 0.2, 0], radius: 0.2}
