#include "tl/sim/truth_adapter.h"

namespace tl {

HelicopterEstimate TrueEstimate(const StateVec& x, const Mat3& R_NH) {
  HelicopterEstimate e;
  e.p_NH_N = PosN(x);
  e.v_NH_N = R_NH * VelH(x);
  e.euler_rad = Euler(x);
  e.w_NH_H = RateH(x);
  e.r_fb = x[idx::kRfb];
  return e;
}

CableMeasurement TrueCable(const CableGeometry& c) {
  CableMeasurement m;
  AnglesFromUnit(c.l_H, &m.alpha_rad, &m.beta_rad);
  m.length_m = c.length_m;
  return m;
}

}  // namespace tl
