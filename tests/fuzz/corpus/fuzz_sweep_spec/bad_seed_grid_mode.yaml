seed: -1
grid_mode: sideways
