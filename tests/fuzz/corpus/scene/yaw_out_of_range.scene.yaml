version: 1
objects:
  p: {kind: prop, shape: sphere, radius: 0.1, position: [0, 1, 0], yaw: 720}
