#include "tl/sim/metrics.h"

#include <algorithm>
#include <cmath>

#include "tl/plant/contact.h"

namespace tl {

TouchScore ScoreTouch(const StateVec& x, const DeckState& deck) {
  // The deck's plane, and its material point's velocity under the CoM.
  const DeckSurface s = DeckSurfaceOf(deck);
  const Vec3 n_N = s.R_NS.col(2);  // into the deck
  const Vec3 r_N = PosN(x) - s.p_NS_N;
  const Vec3 v_rel_N = RotationFromEuler(Euler(x)) * VelH(x) - (s.v_NS_N + s.w_NS_N.cross(r_N));
  // Along the normal and in the plane.
  TouchScore t;
  t.sink_rate_mps = n_N.dot(v_rel_N);
  t.lateral_speed_mps = (v_rel_N - t.sink_rate_mps * n_N).norm();
  t.roll_mismatch_rad = WrapAngle(x[idx::kEuler] - deck.euler_rad[0]);
  t.pitch_mismatch_rad = WrapAngle(x[idx::kEuler + 1] - deck.euler_rad[1]);
  t.position_error_m = (r_N - n_N.dot(r_N) * n_N).norm();
  return t;
}

TrackingErrors ComputeTrackingErrors(const Vec3& p, const Vec3& e, const DeckState& deck,
                                     double z_ref) {
  TrackingErrors t;
  t.x_rel_m = p[0] - deck.p_NS_N[0];
  t.y_rel_m = p[1] - deck.p_NS_N[1];
  t.z_err_m = p[2] - z_ref;
  for (int i = 0; i < 3; ++i) t.att_err_rad[i] = WrapAngle(e[i] - deck.euler_rad[i]);
  return t;
}

void WindowMetrics::AddTick(const TrackingErrors& err, const Inputs& u) {
  ++samples;
  max_abs_x_rel_m = std::max(max_abs_x_rel_m, std::abs(err.x_rel_m));
  max_abs_y_rel_m = std::max(max_abs_y_rel_m, std::abs(err.y_rel_m));
  max_abs_z_err_m = std::max(max_abs_z_err_m, std::abs(err.z_err_m));
  max_abs_att_err_rad = max_abs_att_err_rad.cwiseMax(err.att_err_rad.cwiseAbs());
  const double v[5] = {u.a, u.b, u.dcol, u.dped, u.tension_N};
  for (int i = 0; i < 5; ++i) {
    input_min[i] = std::min(input_min[i], v[i]);
    input_max[i] = std::max(input_max[i], v[i]);
  }
}

void WindowMetrics::AddSolve(bool met, double residual_Nm, int iterations) {
  ++hlc_solves;
  if (!met) ++hlc_failures;
  if (!std::isfinite(residual_Nm)) {
    ++hlc_nonfinite;
    return;
  }
  hlc_max_residual_Nm = std::max(hlc_max_residual_Nm, residual_Nm);
  hlc_max_iterations = std::max(hlc_max_iterations, iterations);
}

}  // namespace tl
