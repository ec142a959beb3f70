open_loop:
  inputs_csv: d
