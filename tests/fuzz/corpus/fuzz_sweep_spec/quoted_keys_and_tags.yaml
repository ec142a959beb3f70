set:
  "helicopter.Xa": !!float 0.1
  description: "quoted \t text"
vary:
  "helicopter.Xu": {grid: [-0.1, !!float -2e-1]}
  ? helicopter.Yv
  : same_as: "helicopter.Xu"
