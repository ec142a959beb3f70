sim:
  [dt_s]: 0.01
