sim:
  duration_s: !!float 2
  dt_s: !!str 0.01
seed: !!int 3
name: !custom tagged
