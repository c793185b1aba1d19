version: 1
objects:
  b: {kind: snowbal, position: [0, 0.2, 0], radius: 0.2}
