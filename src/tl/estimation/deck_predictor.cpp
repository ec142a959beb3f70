#include "tl/estimation/deck_predictor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace tl {

namespace {

// Throws "controller.deck_predictor.<key>: <what> (got <value>)".
[[noreturn]] void Refuse(const char* key, const char* what, double value) {
  char got[64];
  std::snprintf(got, sizeof got, " (got %g)", value);
  throw std::invalid_argument(std::string("controller.deck_predictor.") + key + ": " + what + got);
}

// value / tick_s as a whole number of ticks >= 1, or a refusal naming key.
long long WholeTicks(const char* key, double value, double tick_s) {
  const double n = value / tick_s;
  const long long k = std::llround(n);
  if (k < 1 || std::abs(n - static_cast<double>(k)) > 1e-9 * std::max(1.0, n)) {
    Refuse(key, "must be a whole number (>= 1) of sim.dt_s", value);
  }
  return k;
}

}  // namespace

void DeckPredictorParams::Validate(double tick_s) const {
  const auto positive = [](const char* key, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) Refuse(key, "must be > 0 and finite", v);
  };
  positive("horizon_s", horizon_s);
  positive("step_s", step_s);
  positive("update_s", update_s);
  positive("heave_rate_limit_mps", heave_rate_limit_mps);
  positive("roll_limit_deg", roll_limit_rad * 180.0 / 3.14159265358979323846);
  positive("pitch_limit_deg", pitch_limit_rad * 180.0 / 3.14159265358979323846);
  positive("quiet_index", quiet_index);
  (void)WholeTicks("step_s", step_s, tick_s);
  (void)WholeTicks("update_s", update_s, tick_s);
  if (horizon_s / step_s > DeckForecast::kMaxPoints - 1 + 1e-9) {
    Refuse("horizon_s", "must be at most 400 steps of controller.deck_predictor.step_s", horizon_s);
  }
}

DeckPredictor::DeckPredictor(const DeckPredictorParams& params, double tick_s) : params_(params) {
  params.Validate(tick_s);
  step_ticks_ = WholeTicks("step_s", params.step_s, tick_s);
  update_ticks_ = WholeTicks("update_s", params.update_s, tick_s);
  count_ = 1 + static_cast<int>(std::floor(params.horizon_s / params.step_s + 1e-9));
}

double DeckPredictor::Index(const DeckState& deck) const {
  const double w = deck.v_NS_N[2] / params_.heave_rate_limit_mps;
  const double r = deck.euler_rad[0] / params_.roll_limit_rad;
  const double p = deck.euler_rad[1] / params_.pitch_limit_rad;
  return w * w + r * r + p * p;
}

bool DeckPredictor::Forecast(const DeckEstimator& estimator, long long tick, DeckForecast* out) const {
  out->tick = tick;
  out->count = count_;
  out->step_s = params_.step_s;
  // The deck at each point, from the estimator's oscillators rotated ahead; healthy or not.
  const bool all = estimator.PredictSeries(tick, step_ticks_, count_, out->deck.data());
  out->valid = all && estimator.health(tick).healthy;
  // The index at each point, and the quiet spell from now and the first one ahead.
  out->next_quiet_in_s = -1.0;
  int first_loud = count_;
  for (int m = 0; m < count_; ++m) {
    out->index[m] = Index(out->deck[m]);
    const bool quiet = out->index[m] <= params_.quiet_index;
    if (quiet && out->next_quiet_in_s < 0.0) out->next_quiet_in_s = m * params_.step_s;
    if (!quiet && first_loud == count_) first_loud = m;
  }
  out->quiet_for_s = std::min(first_loud, count_ - 1) * params_.step_s;
  return out->valid;
}

}  // namespace tl
