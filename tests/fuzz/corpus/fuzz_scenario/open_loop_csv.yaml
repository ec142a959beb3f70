sim:
  duration_s: 1
ship:
  kind: static
open_loop:
  inputs_csv: u.csv
