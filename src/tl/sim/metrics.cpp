#include "tl/sim/metrics.h"

#include <algorithm>
#include <cmath>

namespace tl {

void WindowMetrics::AddTick(const Vec3& p, const Vec3& e, const DeckState& deck, double z_ref,
                            const Inputs& u) {
  ++samples;
  max_abs_x_rel_m = std::max(max_abs_x_rel_m, std::abs(p[0] - deck.p_NS_N[0]));
  max_abs_y_rel_m = std::max(max_abs_y_rel_m, std::abs(p[1] - deck.p_NS_N[1]));
  max_abs_z_err_m = std::max(max_abs_z_err_m, std::abs(p[2] - z_ref));
  for (int i = 0; i < 3; ++i) {
    const double err = std::abs(WrapAngle(e[i] - deck.euler_rad[i]));
    max_abs_att_err_rad[i] = std::max(max_abs_att_err_rad[i], err);
  }
  const double v[5] = {u.a, u.b, u.dcol, u.dped, u.tension_N};
  for (int i = 0; i < 5; ++i) {
    input_min[i] = std::min(input_min[i], v[i]);
    input_max[i] = std::max(input_max[i], v[i]);
  }
}

void WindowMetrics::AddSolve(bool met, double residual_Nm, int iterations) {
  ++hlc_solves;
  if (!met) ++hlc_failures;
  hlc_max_residual_Nm = std::max(hlc_max_residual_Nm, residual_Nm);
  hlc_max_iterations = std::max(hlc_max_iterations, iterations);
}

}  // namespace tl
