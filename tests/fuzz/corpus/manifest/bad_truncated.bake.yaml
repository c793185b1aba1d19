# The character file is a truncated glb.
version: 1
character:
  source: truncated.glb
clips:
  idle: Idle
