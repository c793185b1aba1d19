version: 1
characters:
  c: {pack: a.pack, state_machine: a.sm.yaml, position: [0, 0, 0]}
