version: 1
boxes:
  t: {min: [0, 0, 0]}
