#include "tl/sim/metrics.h"

#include <algorithm>
#include <cmath>

namespace tl {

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
