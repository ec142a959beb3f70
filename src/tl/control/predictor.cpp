#include "tl/control/predictor.h"

#include <algorithm>
#include <cmath>

#include "tl/common/rotation.h"

namespace tl {

namespace {

using State = StateVec;  // p_NH_N, euler, v_NH_H, w_NH_H, r_fb (the plant's layout)

// The deck at tau after s.deck, at constant jerk.
DeckState DeckAhead(const FlightState& s, double tau) {
  const DeckState& d = s.deck;
  const double t2 = 0.5 * tau * tau, t3 = tau * tau * tau / 6.0;
  DeckState out = d;
  out.p_NS_N = d.p_NS_N + tau * d.v_NS_N + t2 * d.a_NS_N + t3 * s.deck_jerk_N;
  out.v_NS_N = d.v_NS_N + tau * d.a_NS_N + t2 * s.deck_jerk_N;
  out.a_NS_N = d.a_NS_N + tau * s.deck_jerk_N;
  out.euler_rad = d.euler_rad + tau * d.euler_rate_radps + t2 * d.euler_acc_radps2 + t3 * s.deck_euler_jerk;
  out.euler_rate_radps = d.euler_rate_radps + tau * d.euler_acc_radps2 + t2 * s.deck_euler_jerk;
  out.euler_acc_radps2 = d.euler_acc_radps2 + tau * s.deck_euler_jerk;
  return out;
}

}  // namespace

Vec3 GeometricCable(const HelicopterParams& m, const StateVec& x, const Vec3& p_NS_N) {
  const Mat3 R = RotationFromEuler(Vec3(x.segment<3>(3)));
  const Vec3 d_N = p_NS_N - (Vec3(x.segment<3>(0)) + R * m.r_HC_H);
  return R.transpose() * d_N.normalized();
}

StateVec CorrectedModelDerivative(const HelicopterParams& m, const ModelCorrection* corr, const StateVec& x,
                                  const SentCommand& u, const Vec3& p_NS_N) {
  const Vec3 e = x.segment<3>(3), v_H = x.segment<3>(6), w_H = x.segment<3>(9);
  const double r_fb = x[12];
  const EulerTrig trig(e);
  const Mat3 R = RotationFromEuler(trig);
  const Vec3 d_N = p_NS_N - (Vec3(x.segment<3>(0)) + R * m.r_HC_H);
  const Vec3 l_H = R.transpose() * d_N.normalized();
  const double F = std::max(u.tension_N, 0.0);  // the cable only pulls
  const Inputs in{u.abc[0], u.abc[1], u.abc[2], u.dped, F};
  Wrench wr = BodyWrench(m, R, v_H, w_H, r_fb, in, l_H);
  const Vec3 I(m.Ixx, m.Iyy, m.Izz);
  if (corr != nullptr) {
    // The identified correction, as ModelCorrection defines it.
    wr.force_H += m.m * (corr->force_offset_mps2 + corr->force_rotor.cwiseProduct(ForceInputMatrix(m) * u.abc) +
                         corr->force_cable.cwiseProduct((F / m.m) * l_H));
    wr.moment_H += I.cwiseProduct(corr->moment_offset_radps2) +
                   corr->moment_rotor.cwiseProduct(MomentInputMatrix(m) * u.abc) +
                   corr->moment_tail.cwiseProduct(Vec3(0.0, 0.0, m.Izz * m.Nped * u.dped)) +
                   corr->moment_cable.cwiseProduct(m.r_HC_H.cross(F * l_H));
  }
  return RigidBodyStateDerivative(m, trig, R, v_H, w_H, r_fb, wr);
}


bool PredictAhead(const HelicopterParams& m, const ModelCorrection* corr, const FlightState& now,
                  const SentCommand* commands, int count, double dt, FlightState* ahead) {
  *ahead = now;
  if (count <= 0) return true;
  if (!(std::abs(std::cos(now.heli.euler_rad[1])) >= 1e-6)) return false;
  // The estimate as the plant's state vector (body velocity).
  const HelicopterEstimate& h = now.heli;
  const Mat3 R0 = RotationFromEuler(h.euler_rad);
  State x;
  x << h.p_NH_N, h.euler_rad, R0.transpose() * h.v_NH_N, h.w_NH_H, h.r_fb;
  const Vec3 l0_geo = GeometricCable(m, x, now.deck.p_NS_N);

  // One RK4 step a tick, each command held, the anchor at constant acceleration.
  for (int k = 0; k < count; ++k) {
    const double t0 = k * dt;
    const Vec3 a0 = DeckAhead(now, t0).p_NS_N;
    const Vec3 ah = DeckAhead(now, t0 + 0.5 * dt).p_NS_N;
    const Vec3 a1 = DeckAhead(now, t0 + dt).p_NS_N;
    const SentCommand& u = commands[k];
    const State k1 = CorrectedModelDerivative(m, corr, x, u, a0);
    const State k2 = CorrectedModelDerivative(m, corr, x + 0.5 * dt * k1, u, ah);
    const State k3 = CorrectedModelDerivative(m, corr, x + 0.5 * dt * k2, u, ah);
    const State k4 = CorrectedModelDerivative(m, corr, x + dt * k3, u, a1);
    x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (!x.allFinite() || std::abs(std::cos(x[4])) < 1e-6) {
      *ahead = now;
      return false;
    }
  }

  // The predicted helicopter, deck and cable.
  const double tau = count * dt;
  ahead->deck = DeckAhead(now, tau);
  const Mat3 R = RotationFromEuler(Vec3(x.segment<3>(3)));
  ahead->heli.p_NH_N = x.segment<3>(0);
  ahead->heli.euler_rad = x.segment<3>(3);
  ahead->heli.v_NH_N = R * Vec3(x.segment<3>(6));
  ahead->heli.w_NH_H = x.segment<3>(9);
  ahead->heli.r_fb = x[12];
  const Vec3 l_meas = UnitFromAngles(now.cable.alpha_rad, now.cable.beta_rad);
  const Vec3 l_ahead = (l_meas + GeometricCable(m, x, ahead->deck.p_NS_N) - l0_geo).normalized();
  AnglesFromUnit(l_ahead, &ahead->cable.alpha_rad, &ahead->cable.beta_rad);
  const Vec3 r0 = RotationFromEuler(h.euler_rad) * m.r_HC_H;
  ahead->cable.length_m = now.cable.length_m + (ahead->deck.p_NS_N - (ahead->heli.p_NH_N + R * m.r_HC_H)).norm() -
                          (now.deck.p_NS_N - (h.p_NH_N + r0)).norm();
  return ahead->cable.alpha_rad == ahead->cable.alpha_rad;
}

}  // namespace tl
