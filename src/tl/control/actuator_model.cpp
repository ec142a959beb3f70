#include "tl/control/actuator_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace tl {

ActuatorModel::ActuatorModel(const HelicopterParams& model, const RobustParams& p, const InputLimits& limits,
                             double dt_s)
    : model_(model) {
  try {
    ValidateRotorModel(model);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("robust.rotor_dynamics: model.") + e.what());
  }
  const auto bad = [](const char* key, const char* what) {
    throw std::invalid_argument(std::string("robust.") + key + ": " + what);
  };
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) bad("rotor_dynamics", "the tick must be > 0");
  if (!(std::isfinite(p.servo_tau_s) && p.servo_tau_s >= 0.0)) bad("servo_tau_s", "must be >= 0");
  if (!(std::isfinite(p.servo_rate_per_s) && p.servo_rate_per_s > 0.0)) bad("servo_rate_per_s", "must be > 0");
  if (!(std::isfinite(p.servo_rate_dcol_per_s) && p.servo_rate_dcol_per_s > 0.0)) {
    bad("servo_rate_dcol_per_s", "must be > 0");
  }
  if (!(std::isfinite(p.servo_rate_dped_per_s) && p.servo_rate_dped_per_s > 0.0)) {
    bad("servo_rate_dped_per_s", "must be > 0");
  }
  if (!(std::isfinite(p.cyclic_max) && p.cyclic_max > 0.0)) bad("cyclic_max", "must be > 0");
  alpha_ = p.servo_tau_s > 0.0 ? 1.0 - std::exp(-dt_s / p.servo_tau_s) : 1.0;
  max_move_ = dt_s * Vec4(p.servo_rate_per_s, p.servo_rate_per_s, p.servo_rate_dcol_per_s, p.servo_rate_dped_per_s);
  lo_ = Vec4(-p.cyclic_max, -p.cyclic_max, limits.dcol_min, limits.dped_min);
  hi_ = Vec4(p.cyclic_max, p.cyclic_max, limits.dcol_max, limits.dped_max);

  // The rotor's exact discretisation with its inputs held: the exponential of
  // [[A, I, 0], [0, 0, I], [0, 0, 0]] dt holds e^{A dt}, S1 = int_0^dt e^{A t} dt and
  // S2 = int_0^dt int_0^t e^{A s} ds dt; the end state is e^{A dt} x + S1 B w, the mean
  // (S1 x + S2 B w) / dt.
  const RotorLinearModel lin = RotorLinearization(model);
  Eigen::Matrix<double, 4, 4> B;
  B << lin.B_cyclic, lin.B_rates;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(12, 12);
  N.block<4, 4>(0, 0) = lin.A;
  N.block<4, 4>(0, 4).setIdentity();
  N.block<4, 4>(4, 8).setIdentity();
  const Eigen::MatrixXd E = (N * dt_s).exp();
  const Mat4 S1 = E.block<4, 4>(0, 4), S2 = E.block<4, 4>(0, 8);
  phi_ = E.block<4, 4>(0, 0);
  gamma_ = S1 * B;
  mean_phi_ = S1.topRows<2>() / dt_s;
  mean_gamma_ = (S2 * B).topRows<2>() / dt_s;
  const Mat2 end_cyclic = gamma_.block<2, 2>(0, 0);
  if (!(std::abs(end_cyclic.determinant()) > 0.0) || !end_cyclic.allFinite()) {
    bad("rotor_dynamics", "the rotor's flapping does not respond to the cyclic over a tick");
  }
  end_cyclic_inv_ = end_cyclic.inverse();
}

ActuatorState ActuatorModel::SteadyState(const Vec4& u) const {
  ActuatorState s;
  s.servo = u.cwiseMax(lo_).cwiseMin(hi_);
  s.rotor = RotorSteadyState(model_, s.servo[1], s.servo[0], 0.0, 0.0);
  return s;
}

Vec4 ActuatorModel::ServoAfter(const Vec4& u, const Vec4& servo) const {
  const Vec4 move = (alpha_ * (u - servo)).cwiseMax(-max_move_).cwiseMin(max_move_);
  return (servo + move).cwiseMax(lo_).cwiseMin(hi_);
}

Vec2 ActuatorModel::Step(const Vec4& u, const Vec2& pq, ActuatorState* s) const {
  // The servos move, then the rotor flaps under the cyclic servos' positions held.
  s->servo = ServoAfter(u, s->servo);
  Vec4 w;
  w << s->servo.head<2>(), pq;
  const Vec2 mean = mean_phi_ * s->rotor + mean_gamma_ * w;
  s->rotor = phi_ * s->rotor + gamma_ * w;
  return mean;
}

Vec4 ActuatorModel::CommandFor(const ActuatorState& s, const Vec2& pq, const Vec2& ab_end, double dcol,
                               double dped) const {
  // The servo positions wanted (the cyclic ones those whose tick ends at ab_end), then the
  // commands that move the servos there; where they cannot, as far as they can.
  const Vec2 free_end = phi_.topRows<2>() * s.rotor + gamma_.block<2, 2>(0, 2) * pq;
  Vec4 want;
  want << end_cyclic_inv_ * (ab_end - free_end), dcol, dped;
  const Vec4 move = (want.cwiseMax(lo_).cwiseMin(hi_) - s.servo).cwiseMax(-max_move_).cwiseMin(max_move_);
  return s.servo + move / alpha_;
}

}  // namespace tl
