version: 1
objects:
  b: {kind: snowball, position: [0, 0.2, 0]}
