vary:
  "ship.multisine.roll[\n].amp": {grid: [1]}
