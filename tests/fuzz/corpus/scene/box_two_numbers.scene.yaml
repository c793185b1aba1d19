version: 1
boxes:
  t: {min: [0, 0], max: [1, 1, 1]}
