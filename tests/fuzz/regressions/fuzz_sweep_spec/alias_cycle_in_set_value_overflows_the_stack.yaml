set:
  sim.duration_s: &a [*a]
