#include "tl/control/llc.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <initializer_list>
#include <string>
#include <utility>

namespace tl {

Vec3 LlcInversion(const HelicopterParams& m, const Mat3& R_NH, const Vec3& v_H,
                  const Vec3& w_H, double dped, double tension_N, const Vec3& l_H,
                  const Vec3& a_cmd_N, const ModelCorrection* corr) {
  // E16 per unit mass: J [a b dcol] = R^T a_cmd - f_u - f_cable/m - R^T g.
  Vec3 rhs = R_NH.transpose() * (a_cmd_N - Vec3(0.0, 0.0, m.g_mps2)) -
             AeroForcePerMass(m, v_H, w_H, dped) - (tension_N / m.m) * l_H;
  Vec3 abc;
  if (corr != nullptr) {
    // The corrected model: (1 + rotor) (x) J [a b dcol] = rhs - offset - cable (x) F l / m.
    rhs -= corr->force_offset_mps2 + corr->force_cable.cwiseProduct((tension_N / m.m) * l_H);
    rhs = rhs.cwiseQuotient(Vec3::Ones() + corr->force_rotor);
  }
  // J is lower triangular: forward substitution.
  abc[0] = rhs[0] / m.Xa;
  abc[1] = rhs[1] / m.Yb;
  abc[2] = (rhs[2] - m.Za * abc[0] - m.Zb * abc[1]) / m.Zcol;
  return abc;
}

Vec3 LlcAcceleration(const LlcParams& g, const HelicopterEstimate& est,
                     const PositionReference& ref) {
  return ref.a_N - g.kd_per_s.cwiseProduct(est.v_NH_N - ref.v_N) -
         g.kp_per_s2.cwiseProduct(est.p_NH_N - ref.p_N);
}

PositionReference DeckFollowingReference(double x_d_m, double y_d_m, const DeckState& deck, double h_d_m) {
  return DeckFollowingReference(x_d_m, y_d_m, deck, HeightCommand{h_d_m, 0.0, 0.0});
}

PositionReference DeckFollowingReference(double x_d_m, double y_d_m, const DeckState& deck, const HeightCommand& h) {
  // A held height (rate and acceleration +0) gives the deck's own rates to the bit: v - 0 = v.
  PositionReference ref;
  ref.p_N = Vec3(x_d_m, y_d_m, deck.p_NS_N[2] - h.h_m);
  ref.v_N = Vec3(0.0, 0.0, deck.v_NS_N[2] - h.rate_mps);
  ref.a_N = Vec3(0.0, 0.0, deck.a_NS_N[2] - h.acc_mps2);
  return ref;
}

void ValidateInvertibleForceModel(const HelicopterParams& m) {
  // Each offender by name, so the message maps to the keys the user set.
  const auto list = [](std::initializer_list<std::pair<const char*, bool>> bad) {
    std::string names;
    for (const auto& [name, is_bad] : bad) {
      if (is_bad) names += (names.empty() ? "" : ", ") + std::string(name);
    }
    return names;
  };
  const auto unusable = [](double v) { return !std::isfinite(v) || v == 0.0; };
  const std::string diag = list({{"Xa", unusable(m.Xa)}, {"Yb", unusable(m.Yb)}, {"Zcol", unusable(m.Zcol)}});
  if (!diag.empty()) {
    throw std::invalid_argument("controller model: " + diag +
                                ": must be finite and non-zero (the force input matrix J is not invertible)");
  }
  const std::string coupling = list({{"Za", !std::isfinite(m.Za)}, {"Zb", !std::isfinite(m.Zb)}});
  if (!coupling.empty()) throw std::invalid_argument("controller model: " + coupling + ": must be finite");
  if (!(std::isfinite(m.m) && m.m > 0.0)) {
    throw std::invalid_argument("controller model: m: must be finite and > 0");
  }
}

LowLevelController::LowLevelController(const ControllerParams& params) : params_(params) {
  ValidateInvertibleForceModel(params.model);
  const auto negative = [](const Vec3& g) { return !(g.array() >= 0.0).all(); };
  const bool bad_kp = negative(params.llc.kp_per_s2), bad_kd = negative(params.llc.kd_per_s);
  if (bad_kp || bad_kd) {
    throw std::invalid_argument(std::string("controller llc: ") +
                                (bad_kp && bad_kd ? "kp_per_s2, kd_per_s" : bad_kp ? "kp_per_s2" : "kd_per_s") +
                                ": must be >= 0 in every axis");
  }
}

bool LowLevelController::Update(const HelicopterEstimate& est, const PositionReference& ref,
                                double dped, double tension_N, const Vec3& l_H,
                                const ModelCorrection* corr) {
  // Commanded acceleration and its inversion through the force model.
  const Mat3 R_NH = RotationFromEuler(est.euler_rad);
  const Vec3 v_H = R_NH.transpose() * est.v_NH_N;
  out_.a_cmd_N = LlcAcceleration(params_.llc, est, ref);
  const Vec3 abc = LlcInversion(params_.model, R_NH, v_H, est.w_NH_H, dped, tension_N, l_H,
                                out_.a_cmd_N, corr);
  if (!abc.allFinite()) return false;
  // Clamp to the actuator limits and flag what was cut.
  const InputLimits& L = params_.limits;
  const Vec3 lo(-L.flap_max_rad, -L.flap_max_rad, L.dcol_min);
  const Vec3 hi(L.flap_max_rad, L.flap_max_rad, L.dcol_max);
  out_.abc = abc.cwiseMax(lo).cwiseMin(hi);
  for (int i = 0; i < 3; ++i) out_.saturated[i] = out_.abc[i] != abc[i];
  return true;
}

}  // namespace tl
