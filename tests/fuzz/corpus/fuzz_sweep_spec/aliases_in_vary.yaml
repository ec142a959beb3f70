vary:
  helicopter.Xu: &u {uniform: &r [-0.2, 0.1]}
  helicopter.Yv: {scale: *u}
  helicopter.Zw: {normal: *r}
seeds: &n 3
seed: *n
