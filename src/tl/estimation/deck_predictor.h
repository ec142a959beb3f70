// Deck-motion predictor (issue 14, part 2; docs/landing.md): the deck's heave, roll and
// pitch over a horizon of several seconds from the deck estimator's state (its oscillators
// rotated ahead in closed form, DeckEstimator::PredictSeries), and a quiet-period index in
// the spirit of the Landing Period Designator's energy index:
//
//   I(t) = (w_S(t) / heave_rate_limit)^2 + (phi_S(t) / roll_limit)^2 + (theta_S(t) / pitch_limit)^2,
//
// with w_S the anchor's vertical velocity (heave rate, m/s) and phi_S, theta_S the deck's
// roll and pitch [decision: the three motions a touchdown is scored on; each term 1 at its
// limit]. The deck is quiet while I <= quiet_index. It sees the estimator only (no plant/,
// ship/ or sim/); Forecast allocates nothing and never throws.
#pragma once

#include <array>

#include "tl/common/types.h"
#include "tl/estimation/deck_estimator.h"

namespace tl {

// controller.deck_predictor. Units: s, m/s, rad.
struct DeckPredictorParams {
  bool enabled = false;
  double horizon_s = 8.0;        // how far ahead it predicts, > 0
  double step_s = 0.1;           // between predicted points, a whole number of ticks, > 0
  double update_s = 0.5;         // between forecasts, a whole number of ticks, > 0
  double heave_rate_limit_mps = 0.5;  // the index's normalisers, > 0
  double roll_limit_rad = 3.0 * 3.14159265358979323846 / 180.0;  // 3 deg
  double pitch_limit_rad = 3.0 * 3.14159265358979323846 / 180.0;
  double quiet_index = 1.0;      // quiet while the index is at most this, > 0
  // Throws std::invalid_argument("controller.deck_predictor.<key>: ...") when a value is out
  // of range or horizon_s / step_s exceeds DeckForecast::kMaxPoints - 1.
  void Validate(double tick_s) const;
};

// One forecast: the deck at count points t_s[m] = m step_s from the tick it was made at
// (m = 0 is now), the quiet index there, and what the index says of the horizon.
struct DeckForecast {
  static constexpr int kMaxPoints = 401;
  long long tick = -1;      // the tick it was made at (-1: none yet)
  bool valid = false;       // the estimator was healthy: every channel warmed up, none stale
  int count = 0;
  double step_s = 0.0;
  std::array<DeckState, kMaxPoints> deck{};
  std::array<double, kMaxPoints> index{};
  double quiet_for_s = 0.0;     // from now, the first point not quiet (0: not quiet now; the
                                // horizon: quiet over all of it)
  double next_quiet_in_s = -1;  // from now, when it is first quiet (0: now; -1: not within the horizon)
};

class DeckPredictor {
 public:
  DeckPredictor(const DeckPredictorParams& params, double tick_s);  // validates; throws

  // The forecast from the estimator's state at tick into *out. Returns out->valid.
  bool Forecast(const DeckEstimator& estimator, long long tick, DeckForecast* out) const;
  // The quiet index of one deck state.
  double Index(const DeckState& deck) const;
  const DeckPredictorParams& params() const { return params_; }
  long long update_ticks() const { return update_ticks_; }

 private:
  DeckPredictorParams params_;
  long long step_ticks_ = 1, update_ticks_ = 1;
  int count_ = 1;
};

}  // namespace tl
