vary:
  "ship.multisine.roll[\x01].amp": {poisson: 1}
