#include "tl/estimation/deck_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tl/common/rotation.h"

namespace tl {

namespace {

constexpr int kN = 1 + 3 * kDeckMaxModes;
using Vec = Eigen::Matrix<double, kN, 1>;
using Mat = Eigen::Matrix<double, kN, kN>;

// State layout: level at 0, then q_i at Qi(i), q_i' at Qi(i) + 1, omega_i at Wi(i).
constexpr int Qi(int i) { return 1 + 3 * i; }
constexpr int Wi(int i) { return 3 + 3 * i; }
// States in use: the level and num_modes oscillators. The rest of x and P is zero and is
// left alone: the covariance is updated as the fixed-size leading N x N block alone.
constexpr int ActiveStates(int num_modes) { return 1 + 3 * num_modes; }
template <int N>
using Cov = Eigen::Matrix<double, N, N>;

constexpr double kFreqSigmaFraction = 0.3;  // prior 1-sigma of omega, fraction of the guess
constexpr double kMinFreqRatio = 1.5;       // least ratio between two modes' frequencies
constexpr double kMinGuessRatio = 1.2;      // least ratio between two modes' guesses
constexpr double kBandFactor = 2.0;         // a mode stays within this factor of its guess
constexpr double kNisAlphaSlow = 0.02;      // weight of the health NIS average (~50 samples)
constexpr double kNisAlphaFast = 0.1;       // weight of the inflation NIS average (~10 samples)
constexpr double kNisClamp = 36.0;          // one sample's NIS contribution at most
constexpr double kNisUnhealthy = 5.0;       // slow NIS average above this: unhealthy
constexpr double kNisInflateFrom = 5.0;     // fast NIS average above this: inflate P
constexpr double kNisGateOpen = 10.0;       // fast NIS average above this: gate open
constexpr double kNisRestart = 20.0;        // slow NIS average above this: restart channel
constexpr double kMaxAmpSigmas = 3.0;       // a mode amplitude above this * prior: restart
// Frequencies are held (not updated) for this many periods of the slowest guessed mode
// after a channel's first sample, until the oscillators have locked onto the signal.
constexpr double kFreqHoldPeriods = 1.0;

// h.dot(v) for the measurement row h = [1, (1, 0, 0) per mode], in the order of Eigen's
// SSE2 reduction of a 10-vector (even lanes and odd lanes apart, then the two added), so
// the outputs are those of the full 10 x 10 expressions this replaces, to the bit.
double HDot(int m, const Vec& v) {
  double even = v[0], odd = v[Qi(0)];
  for (int i = 1; i < m; ++i) (Qi(i) % 2 == 0 ? even : odd) += v[Qi(i)];
  return even + odd;
}

// P h for the same h: the level's column plus each q's column, summed in column order.
template <int N>
Vec PTimesH(int m, const Cov<N>& P) {
  Vec out = Vec::Zero();
  for (int j = 0; j < N; ++j) {
    double sum = P(j, 0);
    for (int i = 0; i < m; ++i) sum += P(j, Qi(i));
    out[j] = sum;
  }
  return out;
}

// Channel c's value (0), rate (1) or acceleration (2) in a DeckState.
inline double& Component(DeckState* d, int c, int order) {
  Vec3& v = c < 3 ? (order == 0 ? d->p_NS_N : order == 1 ? d->v_NS_N : d->a_NS_N)
                  : (order == 0 ? d->euler_rad : order == 1 ? d->euler_rate_radps : d->euler_acc_radps2);
  return v[c % 3];
}

// Rotation of one oscillator q'' = -w^2 q by the angle whose cosine and sine are c, s.
inline void RotateModeBy(double w, double c, double s, double* q, double* qd) {
  const double q0 = *q, v0 = *qd;
  *q = c * q0 + s / w * v0;
  *qd = -w * s * q0 + c * v0;
}

// Closed-form rotation of one oscillator q'' = -w^2 q over dt (dt may be negative).
inline void RotateMode(double w, double dt, double* q, double* qd) {
  RotateModeBy(w, std::cos(w * dt), std::sin(w * dt), q, qd);
}

// Propagate mean and covariance of channel c over dt >= 0: P = F P F^T + Qd, with F the
// Jacobian of the closed-form rotation (block diagonal: one 3x3 block per mode, including
// d/domega) and Qd the oscillator's exact discretisation of white acceleration noise at the
// current omega (cross terms with omega neglected).
template <int N>
void Propagate(const DeckEstimatorParams& p, int c, double dt, Vec* x, Cov<N>* P) {
  if (dt <= 0.0) return;
  const double sig2 = p.mode_accel_psd[c] * p.mode_accel_psd[c];
  const double fw2 = p.freq_walk_radps_per_sqrt_s * p.freq_walk_radps_per_sqrt_s;
  (*P)(0, 0) += p.level_walk[c] * p.level_walk[c] * dt;
  for (int i = 0; i < p.num_modes; ++i) {
    // Transition block and its derivative with respect to omega.
    const int k = Qi(i);
    const double w = (*x)[Wi(i)], q0 = (*x)[k], v0 = (*x)[k + 1];
    const double wt = w * dt, cs = std::cos(wt), sn = std::sin(wt);
    Eigen::Matrix3d f;
    f << cs, sn / w, -q0 * dt * sn + v0 * (dt * cs / w - sn / (w * w)),  //
        -w * sn, cs, -q0 * (sn + wt * cs) - v0 * dt * sn,                 //
        0.0, 0.0, 1.0;
    P->template middleCols<3>(k) = (P->template middleCols<3>(k) * f.transpose()).eval();
    P->template middleRows<3>(k) = (f * P->template middleRows<3>(k)).eval();
    // Integral of Phi(tau) b b^T Phi(tau)^T over the gap, b = [0, 1].
    (*P)(k, k) += sig2 * (0.5 * dt - 0.5 * sn * cs / w) / (w * w);
    (*P)(k, k + 1) += sig2 * sn * sn / (2.0 * w * w);
    (*P)(k + 1, k) += sig2 * sn * sn / (2.0 * w * w);
    (*P)(k + 1, k + 1) += sig2 * (0.5 * dt + 0.5 * sn * cs / w);
    (*P)(k + 2, k + 2) += fw2 * dt;
    // Mean.
    (*x)[k] = cs * q0 + sn / w * v0;
    (*x)[k + 1] = -w * sn * q0 + cs * v0;
  }
}

// Bound every variance by its prior (level, q, q' from amplitude_sigma, omega from the
// guess): combinations the data cannot separate (an unexcited mode's frequency, a slow mode
// against the level) would otherwise grow without limit. D P D keeps P positive.
template <int N>
void CapVariances(const DeckEstimatorParams& p, int c, const Vec& x, Cov<N>* P) {
  const double amp = p.amplitude_sigma[c];
  std::array<double, kN> cap{};
  cap[0] = amp * amp;
  for (int i = 0; i < p.num_modes; ++i) {
    const double w = p.initial_freq_radps[i], w_sigma = kFreqSigmaFraction * w;
    cap[Qi(i)] = amp * amp;
    cap[Qi(i) + 1] = x[Wi(i)] * x[Wi(i)] * amp * amp;
    cap[Wi(i)] = w_sigma * w_sigma;
  }
  for (int k = 0; k < N; ++k) {
    const double var = (*P)(k, k);
    if (var <= cap[k]) continue;
    const double f = std::sqrt(cap[k] / var);
    P->row(k) *= f;
    P->col(k) *= f;
  }
}

[[noreturn]] void Bad(const std::string& field, const char* what, double got) {
  std::ostringstream os;
  os << "DeckEstimatorParams." << field << ": " << what << ", got " << got;
  throw std::invalid_argument(os.str());
}

void CheckPositive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0.0)) Bad(field, "must be finite and > 0", v);
}

void CheckNonNegative(const std::string& field, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) Bad(field, "must be finite and >= 0", v);
}

template <std::size_t N>
void CheckArray(const char* name, const std::array<double, N>& a, bool strict) {
  for (std::size_t i = 0; i < N; ++i) {
    const std::string field = std::string(name) + "[" + std::to_string(i) + "]";
    strict ? CheckPositive(field, a[i]) : CheckNonNegative(field, a[i]);
  }
}

}  // namespace

void DeckEstimatorParams::Validate() const {
  CheckPositive("tick_s", tick_s);
  if (num_modes < 1 || num_modes > kDeckMaxModes) {
    Bad("num_modes", "must be in [1, 3]", num_modes);
  }
  CheckPositive("min_freq_radps", min_freq_radps);
  CheckPositive("max_freq_radps", max_freq_radps);
  if (!(max_freq_radps > min_freq_radps)) {
    Bad("max_freq_radps", "must be > min_freq_radps", max_freq_radps);
  }
  for (int i = 0; i < kDeckMaxModes; ++i) {
    const std::string field = "initial_freq_radps[" + std::to_string(i) + "]";
    const double w = initial_freq_radps[i];
    if (!std::isfinite(w)) Bad(field, "must be finite", w);
    if (i < num_modes && (w < min_freq_radps || w > max_freq_radps)) {
      Bad(field, "must be in [min_freq_radps, max_freq_radps]", w);
    }
    for (int j = 0; j < i && i < num_modes; ++j) {
      const double ratio = std::max(w, initial_freq_radps[j]) / std::min(w, initial_freq_radps[j]);
      if (!(ratio >= kMinGuessRatio)) Bad(field, "must be >= 1.2 times apart from the others", w);
    }
  }
  CheckArray("meas_sigma", meas_sigma, true);
  CheckArray("amplitude_sigma", amplitude_sigma, true);
  CheckArray("mode_accel_psd", mode_accel_psd, false);
  CheckArray("level_walk", level_walk, false);
  CheckNonNegative("freq_walk_radps_per_sqrt_s", freq_walk_radps_per_sqrt_s);
  CheckPositive("gate_sigma", gate_sigma);
  CheckPositive("max_coast_s", max_coast_s);
  if (warmup_samples < 1) Bad("warmup_samples", "must be >= 1", warmup_samples);
}

const char* ToString(DeckUpdateStatus s) {
  switch (s) {
    case DeckUpdateStatus::kFused: return "fused";
    case DeckUpdateStatus::kRejected: return "rejected";
    case DeckUpdateStatus::kStale: return "stale";
    case DeckUpdateStatus::kNonFinite: return "non-finite";
  }
  return "unknown";
}

DeckEstimator::DeckEstimator(const DeckEstimatorParams& params) : params_(params) {
  params_.Validate();
  // Frequency bands: each mode within kBandFactor of its guess and [min, max].
  const int m = params_.num_modes;
  const auto& g = params_.initial_freq_radps;
  for (int i = 0; i < m; ++i) {
    band_lo_radps_[i] = std::max(params_.min_freq_radps, g[i] / kBandFactor);
    band_hi_radps_[i] = std::min(params_.max_freq_radps, g[i] * kBandFactor);
  }
  for (int j = 1; j < m; ++j) {  // insertion sort of the modes by guess
    for (int i = j; i > 0 && g[mode_order_[i]] < g[mode_order_[i - 1]]; --i) {
      std::swap(mode_order_[i], mode_order_[i - 1]);
    }
  }
  const double w_min = g[mode_order_[0]];
  freq_hold_s_ = kFreqHoldPeriods * 2.0 * std::numbers::pi / w_min;
  Reset();
}

void DeckEstimator::Reset() {
  // Every channel unfused, its frequencies at the guesses (what frequency_radps reports).
  for (Channel& ch : ch_) {
    ch = Channel{};
    for (int i = 0; i < params_.num_modes; ++i) ch.x[Wi(i)] = params_.initial_freq_radps[i];
  }
  rejected_ = 0;
}

void DeckEstimator::ConstrainModes(StateVec* x) const {
  // Frequencies into their bands, then adjacent ones (in the order of the guesses) at least
  // kMinFreqRatio apart: two modes on one line would be ill-posed. The weaker mode is the
  // one moved, so an intruder does not drag a mode off its line; modes never swap.
  const int m = params_.num_modes;
  std::array<double, kDeckMaxModes> amp{};
  for (int i = 0; i < m; ++i) {
    double& w = (*x)[Wi(i)];
    w = std::clamp(w, band_lo_radps_[i], band_hi_radps_[i]);
    amp[i] = std::hypot((*x)[Qi(i)], (*x)[Qi(i) + 1] / w);
  }
  for (int pass = 0; pass + 1 < m; ++pass) {  // a second pass settles three modes
    for (int j = 0; j + 1 < m; ++j) {
      const int a = mode_order_[j], b = mode_order_[j + 1];
      double& lo = (*x)[Wi(a)];
      double& hi = (*x)[Wi(b)];
      if (hi >= kMinFreqRatio * lo) continue;
      if (amp[a] < amp[b] && hi / kMinFreqRatio >= params_.min_freq_radps) {
        lo = hi / kMinFreqRatio;
      } else {
        hi = std::min(params_.max_freq_radps, lo * kMinFreqRatio);
        lo = hi / kMinFreqRatio;
      }
    }
  }
}

bool DeckEstimator::Diverged(DeckChannel c) const {
  // Innovations consistently far out, an implausible amplitude or a non-finite state.
  const Channel& ch = ch_[c];
  const int n = ActiveStates(params_.num_modes);
  if (!(ch.nis_avg <= kNisRestart) || !ch.x.head(n).allFinite() || !ch.P.topLeftCorner(n, n).allFinite()) {
    return true;
  }
  const double amp_max = kMaxAmpSigmas * params_.amplitude_sigma[c];
  for (int i = 0; i < params_.num_modes; ++i) {
    const double w = ch.x[Wi(i)];
    if (std::hypot(ch.x[Qi(i)], ch.x[Qi(i) + 1] / w) > amp_max) return true;
  }
  return false;
}

bool DeckEstimator::WarmedUp(const Channel& ch) const {
  return ch.fused >= params_.warmup_samples &&
         (ch.tick - ch.first_tick) * params_.tick_s >= freq_hold_s_;
}

void DeckEstimator::Initialise(DeckChannel c, long long tick, double value) {
  // Level at the sample, oscillators at rest with the amplitude prior; the first sample is
  // then fused like any other, which correlates level and oscillators.
  Channel& ch = ch_[c];
  ch = Channel{};
  const double amp = params_.amplitude_sigma[c];
  ch.tick = ch.first_tick = tick;
  ch.x[0] = c == kDeckYaw ? WrapAngle(value) : value;
  ch.P(0, 0) = amp * amp;
  for (int i = 0; i < params_.num_modes; ++i) {
    const double w = params_.initial_freq_radps[i];
    const double w_sigma = kFreqSigmaFraction * w;
    ch.x[Wi(i)] = w;
    ch.P(Qi(i), Qi(i)) = amp * amp;
    ch.P(Qi(i) + 1, Qi(i) + 1) = w * w * amp * amp;
    ch.P(Wi(i), Wi(i)) = w_sigma * w_sigma;
  }
}

DeckUpdateStatus DeckEstimator::Update(DeckChannel c, long long measured_tick, double value) {
  if (c < 0 || c >= kNumDeckChannels) return DeckUpdateStatus::kNonFinite;  // invalid: ignored
  if (!std::isfinite(value)) return DeckUpdateStatus::kNonFinite;
  Channel& ch = ch_[c];
  if (ch.fused > 0 && measured_tick < ch.tick) return DeckUpdateStatus::kStale;
  // First sample, or a filter that has lost the signal for good: start the channel afresh.
  if (ch.fused == 0 || Diverged(c)) Initialise(c, measured_tick, value);

  // One mode: the filter at the size of its four states. Two and three modes keep the
  // full 10 x 10 covariance: at 7 x 7, Eigen's products round differently (in the last
  // bit), and outputs made before this keep theirs.
  if (params_.num_modes == 1) return Fuse<ActiveStates(1)>(c, measured_tick, value);
  return Fuse<kN>(c, measured_tick, value);
}

template <int N>
DeckUpdateStatus DeckEstimator::Fuse(DeckChannel c, long long measured_tick, double value) {
  Channel& ch = ch_[c];
  // Propagate a copy to the sample's tick. While the recent innovations are too large for
  // the covariance (fast NIS average above kNisInflateFrom) the covariance is inflated by
  // their ratio (fading memory), so a filter that has lost the signal re-acquires it.
  const int m = params_.num_modes;
  Vec x = ch.x;
  Cov<N> P = ch.P.topLeftCorner<N, N>();
  Propagate(params_, c, (measured_tick - ch.tick) * params_.tick_s, &x, &P);
  const double inflate = std::max(1.0, ch.nis_fast / kNisInflateFrom);
  if (inflate != 1.0) P *= inflate;
  CapVariances(params_, c, x, &P);
  if ((measured_tick - ch.first_tick) * params_.tick_s < freq_hold_s_) {
    // Frequencies held: uncorrelated with the rest, so they get no gain.
    for (int i = 0; i < m; ++i) {
      const double var = P(Wi(i), Wi(i));
      P.row(Wi(i)).setZero();
      P.col(Wi(i)).setZero();
      P(Wi(i), Wi(i)) = var;
    }
  }

  // Innovation of value = level + sum q, with H = [1, (1, 0, 0) per mode].
  double nu = value - HDot(m, x);
  if (c == kDeckYaw) nu = WrapAngle(nu);
  const double r = params_.meas_sigma[c] * params_.meas_sigma[c];
  Vec ph = PTimesH(m, P);
  double s = std::max(HDot(m, ph), 0.0) + r;  // HPH' >= 0 but for rounding
  const double nis = nu * nu / s;
  const bool outside = !(nis <= params_.gate_sigma * params_.gate_sigma);
  const bool gate_open = ch.nis_fast >= kNisGateOpen;
  const double nis_clamped = std::min(nis, kNisClamp);
  ch.nis_avg += kNisAlphaSlow * (nis_clamped - ch.nis_avg);

  // Gate once warmed up, unless the recent innovations are all large: then the model has
  // lost the signal (a lasting change, not an outlier) and must follow the samples; the
  // likeliest such change, a jump, is given to the level's variance.
  if (WarmedUp(ch) && !gate_open && outside) {
    ch.nis_fast += kNisAlphaFast * (nis_clamped - ch.nis_fast);
    ++rejected_;
    return DeckUpdateStatus::kRejected;
  }
  // The inflation is kept: the past innovations, seen with it, are that much smaller.
  ch.nis_fast = ch.nis_fast / inflate + kNisAlphaFast * (nis_clamped - ch.nis_fast / inflate);
  if (gate_open && outside) {
    P(0, 0) += nu * nu;
    ph = PTimesH(m, P);
    s = std::max(HDot(m, ph), 0.0) + r;
  }

  // Scalar EKF update. Covariance in Joseph form (I - k h')P(I - k h')' + r k k', written
  // out as P - k ph' - ph k' + s k k' (valid for any gain, O(n^2)), then symmetrised.
  const Vec k = ph / s;
  x += k * nu;
  const auto kn = k.head<N>();
  const auto phn = ph.head<N>();
  P += s * kn * kn.transpose() - kn * phn.transpose() - phn * kn.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  ConstrainModes(&x);
  if (c == kDeckYaw) x[0] = WrapAngle(x[0]);

  ch.x = x;
  ch.P.topLeftCorner<N, N>() = P;
  ch.tick = measured_tick;
  ++ch.fused;
  return DeckUpdateStatus::kFused;
}

bool DeckEstimator::Predict(long long tick, DeckState* out) const {
  return PredictSeries(tick, 1, 1, out);
}

bool DeckEstimator::PredictSeries(long long tick0, long long step_ticks, int count, DeckState* out) const {
  if (out == nullptr || count <= 0) return false;
  for (int m = 0; m < count; ++m) out[m] = DeckState{};
  bool all = true;
  const double h = static_cast<double>(step_ticks) * params_.tick_s;
  for (int c = 0; c < kNumDeckChannels; ++c) {
    const Channel& ch = ch_[c];
    if (ch.fused == 0) {
      all = false;
      continue;
    }
    // Each mode's value, rate and acceleration: rotated to tick0 in closed form, then by
    // the step's rotation.
    const double dt = (tick0 - ch.tick) * params_.tick_s;
    for (int m = 0; m < count; ++m) Component(&out[m], c, 0) += ch.x[0];
    for (int i = 0; i < params_.num_modes; ++i) {
      const double w = ch.x[Wi(i)];
      double q = ch.x[Qi(i)], qd = ch.x[Qi(i) + 1];
      RotateMode(w, dt, &q, &qd);
      const double cs = count > 1 ? std::cos(w * h) : 1.0, sn = count > 1 ? std::sin(w * h) : 0.0;
      for (int m = 0; m < count; ++m) {
        if (m > 0) RotateModeBy(w, cs, sn, &q, &qd);
        Component(&out[m], c, 0) += q;
        Component(&out[m], c, 1) += qd;
        Component(&out[m], c, 2) -= w * w * q;
      }
    }
  }
  for (int m = 0; m < count; ++m) out[m].euler_rad[2] = WrapAngle(out[m].euler_rad[2]);
  return all;
}

DeckEstimatorHealth DeckEstimator::health(long long tick) const {
  DeckEstimatorHealth h;
  h.initialised = true;
  h.rejected = rejected_;
  bool warm = true, held = true;  // every channel sampled enough and consistent; past its frequency hold
  for (const Channel& ch : ch_) {
    // A channel never fused is stale; one is warm once sampled enough and consistent, and
    // trusted once past its frequency hold as well.
    if (ch.fused == 0) {
      h.initialised = false;
      ++h.stale_channels;
      continue;
    }
    const double coast_s = std::max(0.0, (tick - ch.tick) * params_.tick_s);
    h.max_coast_s = std::max(h.max_coast_s, coast_s);
    if (coast_s > params_.max_coast_s) ++h.stale_channels;
    if (ch.fused < params_.warmup_samples || !(ch.nis_avg <= kNisUnhealthy)) warm = false;
    if (!WarmedUp(ch)) held = false;
  }
  h.warm = h.initialised && h.stale_channels == 0 && warm;
  h.healthy = h.warm && held;
  return h;
}

double DeckEstimator::frequency_radps(DeckChannel c, int mode) const {
  if (c < 0 || c >= kNumDeckChannels || mode < 0 || mode >= params_.num_modes) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return ch_[c].x[Wi(mode)];
}

}  // namespace tl
