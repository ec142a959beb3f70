#include "tl/estimation/navigator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tl/common/rotation.h"
#include "tl/estimation/tether_geometry.h"

namespace tl {

void NavigatorParams::Validate() const {
  const auto bad = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument("NavigatorParams." + field + ": " + what);
  };
  if (!(std::isfinite(tick_s) && tick_s > 0.0)) bad("tick_s", "must be finite and > 0");
  if (!r_HC_H.allFinite()) bad("r_HC_H", "must be finite");
  if (!(degenerate_tol >= 0.0 && degenerate_tol < 1.0)) bad("degenerate_tol", "must be in [0, 1)");
  if (!(slack_tension_N >= 0.0 && std::isfinite(slack_tension_N))) bad("slack_tension_N", "must be finite and >= 0");
  if (!(std::isfinite(rel_meas_sigma_m) && rel_meas_sigma_m > 0.0)) bad("rel_meas_sigma_m", "must be finite and > 0");
  if (!(std::isfinite(rel_accel_psd) && rel_accel_psd > 0.0)) bad("rel_accel_psd", "must be finite and > 0");
  if (!(rel_max_age_s > 0.0)) bad("rel_max_age_s", "must be > 0");
  if (heli.tick_s != tick_s || deck.tick_s != tick_s) bad("tick_s", "heli.tick_s and deck.tick_s must equal it");
  heli.Validate();
  deck.Validate();
}

Navigator::Navigator(const NavigatorParams& params)
    : params_((params.Validate(), params)), heli_(params.heli), deck_(params.deck) {}

void Navigator::Reset() {
  heli_.Reset();
  deck_.Reset();
  history_ = {};
  out_ = NavigatorOutput{};
  counters_ = NavigatorCounters{};
  roll_prev_rad_ = pitch_prev_rad_ = 0.0;
  e14_pending_ = Pending{};
  e15_pending_ = Pending{};
  angles_late_ = length_late_ = Lateness{};
  rel_started_ = false;
  rel_last_fix_tick_ = -1;
  heli_started_ = false;
}

void Navigator::Count(HeliEstimatorStatus s) {
  switch (s) {
    case HeliEstimatorStatus::kOk: return;
    case HeliEstimatorStatus::kNotStarted: return;  // a first fix without position: waits
    case HeliEstimatorStatus::kStale: ++counters_.stale; return;
    case HeliEstimatorStatus::kNonFinite: ++counters_.nonfinite; return;
    case HeliEstimatorStatus::kSingularPitch: ++counters_.singular_pitch; return;
    case HeliEstimatorStatus::kTickNotIncreasing: ++counters_.tick_not_increasing; return;
  }
}

void Navigator::Count(DeckUpdateStatus s) {
  switch (s) {
    case DeckUpdateStatus::kFused: return;
    case DeckUpdateStatus::kRejected: return;  // the filter's own count: deck_rejected
    case DeckUpdateStatus::kStale: ++counters_.stale; return;
    case DeckUpdateStatus::kNonFinite: ++counters_.nonfinite; return;
  }
}

const Navigator::Snapshot* Navigator::At(long long tick) const {
  if (tick < 0) return nullptr;
  const Snapshot& s = history_[static_cast<size_t>(tick % kHistory)];
  return s.tick == tick ? &s : nullptr;
}

bool Navigator::Step(long long tick, const SensorFrame& f, const Vec3& a_cmd_N, double r_fb) {
  // 1. The helicopter's own state: the raw samples (exact sensors) or the filter.
  if (params_.heli_passthrough) {
    heli_started_ = f.gnss_position.valid && f.gnss_velocity.valid && f.ahrs_euler.valid &&
                    f.body_rates.valid;
    out_.heli.p_NH_N = f.gnss_position.value;
    out_.heli.v_NH_N = f.gnss_velocity.value;
    out_.heli.euler_rad = f.ahrs_euler.value;
    out_.heli.w_NH_H = f.body_rates.value;
    out_.heli_healthy = heli_started_;
  } else {
    Count(heli_.Step(tick, a_cmd_N, f.body_rates.value, f.body_rates.valid));
    const bool same_fix = f.gnss_position.fresh && f.gnss_velocity.fresh &&
                          f.gnss_position.measured_tick == f.gnss_velocity.measured_tick;
    if (same_fix) {
      Count(heli_.FuseGnss(f.gnss_position.measured_tick, &f.gnss_position.value, &f.gnss_velocity.value));
    } else {
      if (f.gnss_position.fresh) Count(heli_.FuseGnss(f.gnss_position.measured_tick, &f.gnss_position.value, nullptr));
      if (f.gnss_velocity.fresh) Count(heli_.FuseGnss(f.gnss_velocity.measured_tick, nullptr, &f.gnss_velocity.value));
    }
    if (f.ahrs_euler.fresh) Count(heli_.FuseAhrs(f.ahrs_euler.measured_tick, f.ahrs_euler.value));
    heli_started_ = heli_.Estimate(&out_.heli) != HeliEstimatorStatus::kNotStarted;
    out_.heli_healthy = heli_started_ && heli_.healthy();
  }
  out_.heli.r_fb = r_fb;

  // 2. Remember this tick's helicopter estimate and cable sample for late samples.
  Snapshot& snap = history_[static_cast<size_t>(tick % kHistory)];
  snap.tick = tick;
  snap.heli_valid = heli_started_;
  snap.p_NH_N = out_.heli.p_NH_N;
  snap.R_NH = RotationFromEuler(out_.heli.euler_rad);
  snap.cable_valid = f.cable_angles_heli.valid && f.cable_length.valid;
  snap.alpha_rad = f.cable_angles_heli.value[0];
  snap.beta_rad = f.cable_angles_heli.value[1];
  snap.length_m = f.cable_length.value[0];
  snap.slack = params_.slack_tension_N > 0.0 && f.cable_tension.valid && f.cable_tension.value[0] < params_.slack_tension_N;
  snap.angles_here = snap.length_here = snap.deck_here = false;
  out_.cable = {snap.alpha_rad, snap.beta_rad, snap.length_m};
  // Each fresh cable sample also goes to the tick it was measured at.
  if (f.cable_angles_heli.fresh) {
    angles_late_ = {tick - f.cable_angles_heli.measured_tick, true};
    if (Snapshot* m = At(f.cable_angles_heli.measured_tick)) {
      m->angles_here = true;
      m->alpha_here_rad = f.cable_angles_heli.value[0];
      m->beta_here_rad = f.cable_angles_heli.value[1];
    }
  }
  if (f.cable_length.fresh) {
    length_late_ = {tick - f.cable_length.measured_tick, true};
    if (Snapshot* m = At(f.cable_length.measured_tick)) {
      m->length_here = true;
      m->length_here_m = f.cable_length.value[0];
      m->length_here_slack = snap.slack;
    }
  }
  if (f.cable_angles_deck.fresh) {
    if (Snapshot* m = At(f.cable_angles_deck.measured_tick)) {
      m->deck_here = true;
      m->alpha_s_here_rad = f.cable_angles_deck.value[0];
      m->beta_s_here_rad = f.cable_angles_deck.value[1];
    }
  }

  // 3. E14: the anchor by loop closure, from the helicopter-end angles and the length of
  // the tick they were measured at, with the helicopter estimate of that tick.
  out_.deck_pos_fresh = false;
  if (f.cable_angles_heli.fresh && f.cable_length.valid) e14_pending_.Push(f.cable_angles_heli.measured_tick);
  SolveE14(tick);
  // The relative state: the tether vector of this tick's sample, no GNSS in it.
  if (params_.relative_from_tether) {
    const Snapshot* s = out_.deck_pos_fresh ? At(out_.deck_pos_meas_tick) : nullptr;
    const Vec3 r = s != nullptr ? Vec3(out_.deck_pos_meas_N - s->p_NH_N) : Vec3::Zero();
    RelativeStep(tick, a_cmd_N, s != nullptr ? &r : nullptr, s != nullptr ? s->tick : -1);
  }

  // 4. E15: deck roll and pitch from both ends of the cable measured at one tick, with the
  // ship's heading.
  out_.deck_tilt_fresh = false;
  if (f.cable_angles_deck.fresh && f.ship_heading.valid) e15_pending_.Push(f.cable_angles_deck.measured_tick);
  SolveE15(tick, f);

  // 5. The ship's heading feeds the yaw channel directly.
  if (f.ship_heading.fresh) {
    Count(deck_.Update(kDeckYaw, f.ship_heading.measured_tick, f.ship_heading.value[0]));
  }

  // 6. The deck state now, and whether the controller may use the whole output.
  const bool deck_started = deck_.Predict(tick, &out_.deck);
  if (rel_started_ &&
      static_cast<double>(tick - rel_last_fix_tick_) * params_.tick_s <= params_.rel_max_age_s) {
    for (int i = 0; i < 3; ++i) {
      out_.deck.p_NS_N[i] = out_.heli.p_NH_N[i] + rel_[i].p_m;
      out_.deck.v_NS_N[i] = out_.heli.v_NH_N[i] + rel_[i].v_mps;
    }
  }
  const DeckEstimatorHealth health = deck_.health(tick);
  out_.deck_healthy = health.healthy;
  counters_.deck_rejected = health.rejected;
  out_.ready = heli_started_ && deck_started && snap.cable_valid;
  return out_.ready;
}

void Navigator::Pending::Push(long long t) {
  if (size == static_cast<int>(tick.size())) Pop();  // the oldest cannot wait longer than the history
  tick[static_cast<size_t>((head + size) % static_cast<int>(tick.size()))] = t;
  ++size;
}

void Navigator::Pending::Pop() {
  head = (head + 1) % static_cast<int>(tick.size());
  --size;
}

Navigator::Snapshot* Navigator::At(long long tick) {
  return const_cast<Snapshot*>(static_cast<const Navigator*>(this)->At(tick));
}

bool Navigator::SampleOf(long long m, long long now, const Lateness& late, bool Snapshot::*here, bool need_valid,
                         const Snapshot** from, bool* held) const {
  *from = nullptr;
  *held = false;
  const Snapshot* s = At(m);
  if (s == nullptr) return true;
  if (s->*here) {
    *from = s;
    return true;
  }
  if (late.seen && now < m + late.age) return false;  // may still come
  if (need_valid && !s->cable_valid) return true;
  // The latest measured before m (the one held at m when the stream has no latency).
  for (long long j = m - 1; j > m - kHistory; --j) {
    const Snapshot* p = At(j);
    if (p == nullptr) break;
    if (p->*here) {
      *from = p;
      return true;
    }
  }
  *from = s;
  *held = true;
  return true;
}

bool Navigator::AnglesAt(long long m, long long now, double* alpha, double* beta, bool* ready) const {
  const Snapshot* p = nullptr;
  bool held = false;
  if (!SampleOf(m, now, angles_late_, &Snapshot::angles_here, true, &p, &held)) return false;
  *ready = p != nullptr;
  if (p != nullptr) {
    *alpha = held ? p->alpha_rad : p->alpha_here_rad;
    *beta = held ? p->beta_rad : p->beta_here_rad;
  }
  return true;
}

bool Navigator::LengthAt(long long m, long long now, double* length, bool* ready, bool* slack) const {
  const Snapshot* p = nullptr;
  bool held = false;
  if (!SampleOf(m, now, length_late_, &Snapshot::length_here, false, &p, &held)) return false;
  *ready = p != nullptr;
  if (p != nullptr) {
    *length = held ? p->length_m : p->length_here_m;
    *slack = held ? p->slack : p->length_here_slack;
  }
  return true;
}

const Navigator::Snapshot* Navigator::PendingFront(Pending* q) {
  while (q->size > 0) {
    if (const Snapshot* s = At(q->Front())) return s;
    ++counters_.missing_history;
    q->Pop();
  }
  return nullptr;
}

void Navigator::SolveE14(long long now) {
  // In the order the angles arrived, each as soon as its tick's length is known. All go to
  // the deck filter; the relative filter takes the last of the tick (deck_pos_meas_*).
  while (const Snapshot* s = PendingFront(&e14_pending_)) {
    const long long m = s->tick;
    double alpha = 0.0, beta = 0.0, length = 0.0;
    bool angles_ready = false, length_ready = false, slack = false;
    if (!AnglesAt(m, now, &alpha, &beta, &angles_ready) || !LengthAt(m, now, &length, &length_ready, &slack)) return;
    e14_pending_.Pop();
    if (!s->heli_valid || !angles_ready || !length_ready) continue;
    if (slack) {
      ++counters_.slack_samples;  // the rope paid out, not the distance: no anchor from it
      continue;
    }
    const Vec3 p = DeckPositionFromTether(s->p_NH_N, s->R_NH, params_.r_HC_H, length, alpha, beta);
    for (int i = 0; i < 3; ++i) Count(deck_.Update(static_cast<DeckChannel>(kDeckX + i), s->tick, p[i]));
    out_.deck_pos_meas_N = p;
    out_.deck_pos_meas_tick = s->tick;
    out_.deck_pos_fresh = true;
  }
}

void Navigator::SolveE15(long long now, const SensorFrame& f) {
  // In the order the deck-end angles arrived, each as soon as its tick's helicopter-end
  // angles are known.
  while (const Snapshot* s = PendingFront(&e15_pending_)) {
    const long long m = s->tick;
    double alpha = 0.0, beta = 0.0;
    bool ready = false;
    if (!AnglesAt(m, now, &alpha, &beta, &ready)) return;
    e15_pending_.Pop();
    if (!s->heli_valid || !s->cable_valid || !s->deck_here || !ready) continue;
    if (s->slack) {
      ++counters_.slack_samples;  // a slack tether's ends do not point at each other
      continue;
    }
    const DeckTiltResult r = DeckTiltFromTether(s->R_NH, alpha, beta, s->alpha_s_here_rad, s->beta_s_here_rad,
                                                f.ship_heading.value[0], roll_prev_rad_, pitch_prev_rad_,
                                                params_.degenerate_tol);
    if (r.status == DeckTiltStatus::kOk) {
      ++counters_.tilt_solved;
      roll_prev_rad_ = r.roll_rad;
      pitch_prev_rad_ = r.pitch_rad;
      Count(deck_.Update(kDeckRoll, s->tick, r.roll_rad));
      Count(deck_.Update(kDeckPitch, s->tick, r.pitch_rad));
      out_.deck_roll_meas_rad = r.roll_rad;
      out_.deck_pitch_meas_rad = r.pitch_rad;
      out_.deck_tilt_meas_tick = s->tick;
      out_.deck_tilt_fresh = true;
    } else if (r.status == DeckTiltStatus::kDegenerate) {
      ++counters_.tilt_degenerate;
    } else {
      ++counters_.tilt_inconsistent;
    }
  }
}

void Navigator::RelativeStep(long long tick, const Vec3& a_cmd_N, const Vec3* r_meas_N,
                             long long meas_tick) {
  const double dt = params_.tick_s;
  // Start at the first sample: position measured, velocity unknown (1 m/s).
  const double R = params_.rel_meas_sigma_m * params_.rel_meas_sigma_m;
  if (!rel_started_) {
    if (r_meas_N == nullptr) return;
    for (int i = 0; i < 3; ++i) rel_[i] = PosVelFilter{(*r_meas_N)[i], 0.0, R, 0.0, 1.0};
    rel_started_ = true;
    rel_last_fix_tick_ = meas_tick;
    return;
  }
  // Predict one tick with the input a_deck - a_cmd held over it (the deck filter's
  // acceleration of the last tick, the LLC's command of the interval).
  const double q = params_.rel_accel_psd * params_.rel_accel_psd;
  Vec3 u;
  for (int i = 0; i < 3; ++i) {
    const double ui = out_.deck.a_NS_N[i] - a_cmd_N[i];
    u[i] = std::isfinite(ui) ? ui : 0.0;
    rel_[i].Predict(dt, u[i], q);
  }
  if (r_meas_N == nullptr) return;
  // Fuse the sample; a late one as the position of its tick, r(now) - late v(now) + late^2 u / 2
  // with the input u held over the delay.
  const double late_s = static_cast<double>(tick - meas_tick) * dt;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite((*r_meas_N)[i])) return;
  }
  for (int i = 0; i < 3; ++i) {
    rel_[i].FuseDelayedPosition((*r_meas_N)[i] - 0.5 * late_s * late_s * u[i], late_s, R);
  }
  rel_last_fix_tick_ = meas_tick;
}

}  // namespace tl
