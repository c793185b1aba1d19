version: 1
characters:
  c: {state_machine: a.sm.yaml, position: [0, 0]}
