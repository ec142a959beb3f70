// Deck-state estimator (issue 4, docs/model.md section 13): from measured deck pose samples
// (E14 position, E15 roll/pitch, the ship's heading) it produces what the controller needs
// -- position, attitude, their rates and accelerations -- at any tick, predicting through
// gaps and latency. No plant/ dependency: it sees measurements only.
//
// Model, per channel c (x, y, z of the anchor in N; roll, pitch, yaw of the deck):
//   value_c(t) = level_c(t) + sum_i q_ci(t),   q_ci'' = -omega_ci^2 q_ci,
// a slowly walking level plus num_modes harmonic oscillators whose frequencies omega_ci are
// states of an extended Kalman filter (they random-walk slowly and are clamped to
// [min_freq_radps, max_freq_radps]). Channels are independent filters, each kept at the
// tick of its last fused sample; Predict propagates every channel in closed form (the
// oscillator's rotation over the gap), so rates (sum q') and accelerations
// (sum -omega^2 q) come from the same state.
//
// What keeps the frequency states well posed [decision] (each found necessary on the
// two-mode multisine decks of the tests; see the .cpp for the constants):
//  - after a channel's first sample the frequencies are held for one period of the
//    slowest guess, until the oscillators have locked onto the signal;
//  - mode i stays within a factor 2 of its guess, modes keep the order of their guesses
//    and adjacent ones stay >= 1.5 times apart (the weaker one is moved): two modes on one
//    line are ill-posed. The guesses must differ by a factor >= 1.2;
//  - every variance is bounded by its prior; while the recent innovations are too large for
//    the covariance it is inflated by their ratio (fading memory); when they all are, the
//    gate opens and the jump goes to the level (a lasting step is followed, an isolated
//    outlier is rejected);
//  - a channel whose innovations stay far out, or whose mode amplitude exceeds 3
//    amplitude_sigma, is restarted from its next sample (frequencies back at the guesses).
// The guesses are shared by all channels; each channel learns its own frequencies.
//
// Update, Predict and health() allocate nothing and never throw; the constructor
// validates its parameters and throws std::invalid_argument naming the field.
#pragma once

#include <array>

#include "tl/common/types.h"

namespace tl {

inline constexpr int kDeckMaxModes = 3;

// Channels in the order of DeckState's position then Euler angles.
enum DeckChannel { kDeckX = 0, kDeckY, kDeckZ, kDeckRoll, kDeckPitch, kDeckYaw, kNumDeckChannels };

// Parameters. Units: m for x, y, z; rad for roll, pitch, yaw; per channel in DeckChannel order.
// Tuned defaults [measured with the feeds of tests/test_deck_estimator.cpp: paper deck,
// 1.5 cm position noise plus a ~1 cm slow bias, 0.1 deg attitude noise, 50 Hz (heading
// 10 Hz), guess 24 % low, 3 seeds; two-line multisine deck, two modes, guesses 25 % off
// towards each other, 5 seeds x 6 channels, 300 s; "failed" = a frequency > 10 % off at
// the end]:
//  - meas_sigma: the expected feed (E14 1-2 cm, E15 and heading 0.1 deg).
//  - mode_accel_psd 0.005 m/s^2 and 0.001 rad/s^2 per sqrt(Hz) (placeholders 0.05/0.01)
//    and freq_walk 0.005 rad/s/sqrt(s) (placeholder 0.02): paper roll RMS 0.023 deg (0.036
//    with the placeholders), heave acceleration RMS 23 mm/s^2 (42), worst frequency error
//    after 10 s 0.015 rad/s (0.028); multisine 0 of 30 runs failed (placeholders: 6).
//    freq_walk 0.02 with these psd: 5 failed; psd x2 or x0.5: 0 failed, accuracy within
//    10 %; the choice sits in the middle of the working range.
//  - warmup_samples 25 (0.5 s at 50 Hz, 2.5 s for the 10 Hz heading; the frequency hold
//    usually ends later): with 50 the heading channel of paper-measured stayed unwarmed
//    until 5 s, past the settle time, although its estimate was good. In the stand-alone
//    paper test here the estimate is healthy from 4.9 s, its frequencies within 1 % from
//    4.8 s (the frequency hold ends at 2.6 s).
struct DeckEstimatorParams {
  double tick_s = 0.02;  // tick of the measured_tick/tick arguments (s), > 0
  int num_modes = 1;     // oscillators per channel, 1..kDeckMaxModes
  // Initial frequency guesses of the modes (rad/s), the first num_modes used, each in
  // [min_freq_radps, max_freq_radps] and >= 1.2 times apart. The filter tracks them from
  // there, each within a factor 2 of its guess, all channels from the same guesses.
  std::array<double, kDeckMaxModes> initial_freq_radps{3.0, 1.5, 6.0};
  double min_freq_radps = 0.2;   // > 0
  double max_freq_radps = 12.0;  // > min_freq_radps
  // Measurement noise of each channel's samples (1 sigma), > 0.
  std::array<double, kNumDeckChannels> meas_sigma{0.015, 0.015, 0.015, 0.00175, 0.00175, 0.00175};
  // Prior 1-sigma of each channel's oscillation amplitude at the first sample, > 0.
  std::array<double, kNumDeckChannels> amplitude_sigma{1.0, 1.0, 1.0, 0.2, 0.2, 0.2};
  // Process noise: oscillator acceleration white noise (units/s^2/sqrt(Hz)), level walk
  // (units/sqrt(s)), frequency walk (rad/s/sqrt(s)); all >= 0, per channel where an array.
  std::array<double, kNumDeckChannels> mode_accel_psd{0.005, 0.005, 0.005, 0.001, 0.001, 0.001};
  std::array<double, kNumDeckChannels> level_walk{0.002, 0.002, 0.002, 0.0002, 0.0002, 0.0002};
  double freq_walk_radps_per_sqrt_s = 0.005;
  // Innovation gate: a sample whose normalised innovation |nu| / sqrt(S) exceeds it is
  // rejected (counted, not fused); > 0. Not applied until the channel has warmed up.
  double gate_sigma = 6.0;
  // Health: a channel is stale when its last fused sample is older than max_coast_s (s, > 0).
  double max_coast_s = 3.0;
  // Samples a channel needs before its frequencies are trusted (health) and gating starts,
  // >= 1; the frequency hold (one period of the slowest guess) must be over as well.
  int warmup_samples = 25;
  void Validate() const;  // throws std::invalid_argument("DeckEstimatorParams.<field>: ...")
};

enum class [[nodiscard]] DeckUpdateStatus {
  kFused,      // sample fused
  kRejected,   // failed the innovation gate; state unchanged
  kStale,      // measured_tick before the channel's last fused sample; ignored
  kNonFinite,  // value not finite; ignored
};
const char* ToString(DeckUpdateStatus s);

// Health of the whole estimate at a tick. healthy: every channel has warmed up, none is
// stale and none has had its innovations consistently out of bounds.
struct DeckEstimatorHealth {
  bool healthy = false;
  bool initialised = false;  // every channel has at least one fused sample
  // healthy but for the frequency hold: every channel has fused warmup_samples, none is
  // stale and none inconsistent.
  bool warm = false;
  int stale_channels = 0;    // channels with no fused sample within max_coast_s
  long long rejected = 0;    // samples rejected by the gate, all channels, since Reset
  double max_coast_s = 0.0;  // largest time since a channel's last fused sample (s)
};

class DeckEstimator {
 public:
  explicit DeckEstimator(const DeckEstimatorParams& params);  // validates; throws
  void Reset();  // forget everything (as constructed)

  // Fuse a sample of channel c measured at measured_tick (may be older than the current
  // tick: latency). For kDeckYaw the innovation is wrapped to (-pi, pi].
  // An invalid c is ignored (kNonFinite).
  DeckUpdateStatus Update(DeckChannel c, long long measured_tick, double value);

  // The deck state at tick (>= each channel's last fused tick; an earlier tick is
  // predicted backwards in closed form). Channels never fused give 0. Returns false when
  // not every channel has been fused at least once (out is still written).
  // Euler rates and accelerations are the derivatives of the ZYX Euler angles; yaw is
  // wrapped to (-pi, pi].
  [[nodiscard]] bool Predict(long long tick, DeckState* out) const;
  // Predict at the count ticks tick0 + m step_ticks, m = 0 .. count - 1, into out[m]: the
  // first in closed form as Predict, the rest by one rotation a step (no trigonometry
  // beyond the first and the step's).
  [[nodiscard]] bool PredictSeries(long long tick0, long long step_ticks, int count, DeckState* out) const;

  DeckEstimatorHealth health(long long tick) const;
  // Current estimate (the guess before the first sample); NaN for an invalid c or mode.
  double frequency_radps(DeckChannel c, int mode) const;
  const DeckEstimatorParams& params() const { return params_; }

 private:
  static constexpr int kMaxStates = 1 + 3 * kDeckMaxModes;  // level, then (q, q', omega) per mode
  using StateVec = Eigen::Matrix<double, kMaxStates, 1>;
  using StateMat = Eigen::Matrix<double, kMaxStates, kMaxStates>;
  // One channel's filter. Modes beyond num_modes keep zero state and zero covariance.
  struct Channel {
    StateVec x = StateVec::Zero();
    StateMat P = StateMat::Zero();
    long long tick = 0;            // tick the state refers to (that of the last fused sample)
    long long first_tick = 0;      // tick of the first fused sample
    long long fused = 0;           // samples fused
    double nis_avg = 1.0;          // running mean of the normalised innovation squared (slow)
    double nis_fast = 1.0;         // the same, fast (drives covariance inflation)
  };
  // The channel's state and covariance at its first sample (before fusing it).
  void Initialise(DeckChannel c, long long tick, double value);
  // Update's propagation and fusion, with the covariance at the N active states' size.
  template <int N>
  DeckUpdateStatus Fuse(DeckChannel c, long long measured_tick, double value);
  // After an update: each frequency into its band, adjacent modes kept apart.
  void ConstrainModes(StateVec* x) const;
  // Lost for good: consistently huge innovations, implausible amplitude or non-finite.
  bool Diverged(DeckChannel c) const;
  // warmup_samples fused and the frequency hold (one period of the slowest guess) over.
  bool WarmedUp(const Channel& ch) const;
  DeckEstimatorParams params_;
  std::array<Channel, kNumDeckChannels> ch_{};
  std::array<double, kDeckMaxModes> band_lo_radps_{}, band_hi_radps_{};  // per-mode bounds
  std::array<int, kDeckMaxModes> mode_order_{0, 1, 2};  // mode indices by ascending guess
  double freq_hold_s_ = 0.0;  // frequencies are not updated this long after a first sample
  long long rejected_ = 0;
};

}  // namespace tl
