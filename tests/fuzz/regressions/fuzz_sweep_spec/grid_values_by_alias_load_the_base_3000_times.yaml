grid_mode: one_at_a_time
vary:
  helicopter.Xu: {grid: &g [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]}
  helicopter.Xa: {grid: *g}
  helicopter.Yv: {grid: *g}
  helicopter.Yb: {grid: *g}
  helicopter.Yped: {grid: *g}
  helicopter.Lu: {grid: *g}
  helicopter.Lv: {grid: *g}
  helicopter.Lw: {grid: *g}
  helicopter.Lb: {grid: *g}
  helicopter.Mu: {grid: *g}
  helicopter.Mv: {grid: *g}
  helicopter.Mw: {grid: *g}
  helicopter.Ma: {grid: *g}
  helicopter.Mcol: {grid: *g}
  helicopter.Nv: {grid: *g}
  helicopter.Np: {grid: *g}
  helicopter.Nw: {grid: *g}
  helicopter.Nr: {grid: *g}
  helicopter.Nrfb: {grid: *g}
  helicopter.Ncol: {grid: *g}
  helicopter.Nped: {grid: *g}
  helicopter.Kr: {grid: *g}
  helicopter.Krfb: {grid: *g}
  helicopter.Za: {grid: *g}
  helicopter.Zb: {grid: *g}
  helicopter.Zw: {grid: *g}
  helicopter.Zr: {grid: *g}
  helicopter.Zcol: {grid: *g}
  helicopter.Ab: {grid: *g}
  helicopter.Ac: {grid: *g}
