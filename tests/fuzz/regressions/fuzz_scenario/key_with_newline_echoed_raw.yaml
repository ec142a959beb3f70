sim:
  "dt\ns": 1
