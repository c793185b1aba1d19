# The character file does not exist.
version: 1
character:
  source: no_such_character.glb
clips:
  idle: Idle
