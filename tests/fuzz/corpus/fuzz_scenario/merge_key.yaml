base: &b {duration_s: 2}
sim:
  <<: *b
  dt_s: 0.01
