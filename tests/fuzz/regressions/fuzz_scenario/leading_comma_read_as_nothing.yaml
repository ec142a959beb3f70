, a
sim:
  duration_s: 1
