#include "tl/plant/contact.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace tl {

void ValidateSkidContact(const SkidContactParams& p) {
  if (!(p.front_m > p.back_m)) {
    char got[96];
    std::snprintf(got, sizeof got, " (got %g against %g)", p.back_m, p.front_m);
    throw std::invalid_argument(std::string("plant.contact.back_m: must be < plant.contact.front_m") + got);
  }
}

std::array<Vec3, kSkidPoints> SkidPoints_H(const SkidContactParams& p) {
  const double y = p.half_track_m, z = p.height_m;
  return {Vec3(p.front_m, -y, z), Vec3(p.back_m, -y, z), Vec3(p.front_m, y, z), Vec3(p.back_m, y, z)};
}

DeckSurface DeckSurfaceOf(const DeckState& deck) {
  const EulerTrig trig(deck.euler_rad);
  DeckSurface s;
  s.p_NS_N = deck.p_NS_N;
  s.v_NS_N = deck.v_NS_N;
  s.R_NS = RotationFromEuler(trig);
  s.w_NS_N = s.R_NS * (EulerRateMatrixInverse(trig) * deck.euler_rate_radps);
  return s;
}

namespace {

// A contact point's place and motion in N, and the deck's under it.
struct PointMotion {
  Vec3 p_N;      // the point (m)
  Vec3 v_rel_N;  // its velocity less the deck's material point there (m/s)
};

PointMotion PointAt(const Vec3& r_HP_H, const Vec3& p_NH_N, const Mat3& R_NH, const Vec3& v_NH_H, const Vec3& w_NH_H,
                    const DeckSurface& s) {
  PointMotion m;
  m.p_N = p_NH_N + R_NH * r_HP_H;
  const Vec3 v_N = R_NH * (v_NH_H + w_NH_H.cross(r_HP_H));
  m.v_rel_N = v_N - (s.v_NS_N + s.w_NS_N.cross(m.p_N - s.p_NS_N));
  return m;
}

// The stick anchor of point i in N.
Vec3 AnchorN(const DeckSurface& s, const StickAnchors& anchors, int i) {
  return s.p_NS_N + s.R_NS * Vec3(anchors[2 * i], anchors[2 * i + 1], 0.0);
}

// v less its part along the unit normal n.
Vec3 Tangential(const Vec3& v, const Vec3& n) { return v - n.dot(v) * n; }

}  // namespace

SkidContactResult SkidContact(const SkidContactParams& p, const Vec3& p_NH_N, const Mat3& R_NH, const Vec3& v_NH_H,
                              const Vec3& w_NH_H, const DeckSurface& surface, const StickAnchors& anchors) {
  SkidContactResult out;
  const Vec3 n_N = surface.R_NS.col(2);  // into the deck
  const std::array<Vec3, kSkidPoints> points = SkidPoints_H(p);
  Vec3 f_N_total = Vec3::Zero();
  for (int i = 0; i < kSkidPoints; ++i) {
    const Vec3& r_HP_H = points[i];
    const PointMotion m = PointAt(r_HP_H, p_NH_N, R_NH, v_NH_H, w_NH_H, surface);
    // Normal: the depth below the plane and its rate, the force pushing only.
    const double d = n_N.dot(m.p_N - surface.p_NS_N);
    out.depth_m[i] = d;
    if (d <= 0.0) continue;
    const double fn = std::max(0.0, p.stiffness_N_per_m * d + p.damping_Ns_per_m * n_N.dot(m.v_rel_N));
    if (fn <= 0.0) continue;
    out.normal_N[i] = fn;
    out.normal_total_N += fn;
    ++out.touching;
    // Friction: the stick spring and damper in the plane, capped at mu F_n.
    const Vec3 stretch_N = Tangential(m.p_N - AnchorN(surface, anchors, i), n_N);
    Vec3 ft_N = -(p.stick_stiffness_N_per_m * stretch_N + p.stick_damping_Ns_per_m * Tangential(m.v_rel_N, n_N));
    const double cap = p.friction * fn, ft = ft_N.norm();
    if (ft > cap) ft_N *= cap / ft;
    // The point's force, and its moment about the CoM in body axes.
    const Vec3 f_N = ft_N - fn * n_N;
    f_N_total += f_N;
    out.moment_H += r_HP_H.cross(R_NH.transpose() * f_N);
  }
  out.force_H = R_NH.transpose() * f_N_total;
  return out;
}

bool SlipStickAnchors(const SkidContactParams& p, const Vec3& p_NH_N, const Mat3& R_NH, const DeckSurface& surface,
                      const SkidContactResult& contact, StickAnchors* anchors) {
  const Mat3 R_SN = surface.R_NS.transpose();
  const Vec3 n_N = surface.R_NS.col(2);
  const std::array<Vec3, kSkidPoints> points = SkidPoints_H(p);
  bool slipped = false;
  for (int i = 0; i < kSkidPoints; ++i) {
    const Vec3 p_N = p_NH_N + R_NH * points[i];
    const Vec3 over_S = R_SN * (p_N - surface.p_NS_N);  // the point in deck axes
    // A point not pushing: its anchor under it.
    if (contact.normal_N[i] <= 0.0) {
      (*anchors)[2 * i] = over_S[0];
      (*anchors)[2 * i + 1] = over_S[1];
      continue;
    }
    // A pushing point: the anchor slips toward it until the spring pulls mu F_n.
    const Vec3 stretch_N = Tangential(p_N - AnchorN(surface, *anchors, i), n_N);
    const double reach_m = p.friction * contact.normal_N[i] / p.stick_stiffness_N_per_m, s = stretch_N.norm();
    if (s <= reach_m) continue;
    const Vec3 anchor_S = R_SN * (p_N - (reach_m / s) * stretch_N - surface.p_NS_N);
    (*anchors)[2 * i] = anchor_S[0];
    (*anchors)[2 * i + 1] = anchor_S[1];
    slipped = true;
  }
  return slipped;
}

}  // namespace tl
