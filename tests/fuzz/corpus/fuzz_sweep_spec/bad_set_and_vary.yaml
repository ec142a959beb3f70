set:
  helicopter.Xu: 1
vary:
  helicopter.Xu: {grid: [1]}
