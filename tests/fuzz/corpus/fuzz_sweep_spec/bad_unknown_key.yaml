base: paper
varyy: {}
vary:
  helicopter.Xuu: {grid: [1]}
