// The deck-motion predictor (issue 14, part 2; docs/landing.md): on a known deck its error
// grows no faster than its frequency error's phase drift allows (a bound derived below);
// its quiet index is the formula's on the deck it forecasts and its spells follow the index;
// it refuses what it cannot do, naming the key; in the loop it reports its error against
// the true deck and changes nothing of the flight.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tl/config/scenario.h"
#include "tl/estimation/deck_estimator.h"
#include "tl/estimation/deck_predictor.h"
#include "tl/ship/deck_motion.h"
#include "tl/sim/output.h"
#include "tl/sim/simulator.h"

namespace {

constexpr double kTick = 0.02;

// A deck estimator fed the paper's deck for t_s, every tick, as the autopilot's truth mode
// feeds its own; with noise, each sample carries the estimator's own meas_sigma of white
// noise (seeded).
tl::DeckEstimator FedPapersDeck(double t_s, bool noise) {
  const tl::DeckEstimatorParams params;
  tl::DeckEstimator est{params};
  const tl::DeckMotionParams deck = tl::PaperDeckMotion();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto sample = [&](int c, double v) { return noise ? v + params.meas_sigma[c] * unit(rng) : v; };
  for (long long k = 0; k * kTick <= t_s + 1e-9; ++k) {
    const tl::DeckState d = tl::DeckAt(deck, k * kTick);
    for (int c = 0; c < 3; ++c) {
      (void)est.Update(static_cast<tl::DeckChannel>(tl::kDeckX + c), k, sample(tl::kDeckX + c, d.p_NS_N[c]));
      (void)est.Update(static_cast<tl::DeckChannel>(tl::kDeckRoll + c), k, sample(tl::kDeckRoll + c, d.euler_rad[c]));
    }
  }
  return est;
}

TEST(DeckPredictor, OnThePapersDeckItsErrorGrowsNoFasterThanItsFrequencyErrorAllows) {
  // The bound, for a channel that is one sinusoid A cos(w t + psi) and a filter with one
  // mode at w^ and a level l^: the forecast is l^ + A^ cos(w^ tau + psi^), so its error is
  //   e(tau) = l^ + m cos(w^ tau + chi) + r(tau),  |r(tau)| <= A |w^ - w| tau,
  // m the forecast's phasor error at w^ (|cos a - cos b| <= |a - b|). Over its first period
  // T^ = 2 pi / w^, sampled every h, max |e| = E_T >= (|l^| + m) cos(w^ h / 2) - A |dw| T^, so
  //   |e(tau)| <= (E_T + A |dw| T^) / cos(w^ h / 2) + A |dw| tau   for every tau
  // (and 1e-12 A more for the rotations' rounding). Asserted at every point of an 8 s
  // forecast after 60 s of the paper's deck sampled with the estimator's own noise (1.5 cm,
  // 0.1 deg), for the heave, roll and pitch; and the bound is small there: the frequencies
  // within 1e-2 rad/s of pi, the bound under 3 cm of heave and 0.5 deg at 8 s (measured on
  // this seed: errors 1.1 cm, 0.067 and 0.16 deg, bounds 1.4 cm, 0.096 and 0.24 deg; the
  // bound holds on any). Without noise the filter locks on: the errors are 1e-15.
  const tl::DeckEstimator est = FedPapersDeck(60.0, true);
  const long long tick = std::llround(60.0 / kTick);
  tl::DeckPredictorParams pp;
  pp.enabled = true;
  const tl::DeckPredictor predictor(pp, kTick);
  auto f = std::make_unique<tl::DeckForecast>();
  ASSERT_TRUE(predictor.Forecast(est, tick, f.get()));
  ASSERT_EQ(f->count, 81);
  const tl::DeckMotionParams deck = tl::PaperDeckMotion();
  const double w = std::numbers::pi;
  struct Channel {
    tl::DeckChannel c;
    double amp;
    double (*of)(const tl::DeckState&);
    double worst_at_8s;
  };
  const double five_deg = 5.0 * std::numbers::pi / 180;
  for (const Channel& ch :
       {Channel{tl::kDeckZ, 0.2, [](const tl::DeckState& d) { return d.p_NS_N[2]; }, 0.03},
        Channel{tl::kDeckRoll, five_deg, [](const tl::DeckState& d) { return d.euler_rad[0]; }, 0.5 * std::numbers::pi / 180},
        Channel{tl::kDeckPitch, five_deg, [](const tl::DeckState& d) { return d.euler_rad[1]; }, 0.5 * std::numbers::pi / 180}}) {
    SCOPED_TRACE(ch.c);
    const double w_hat = est.frequency_radps(ch.c, 0), dw = std::abs(w_hat - w);
    EXPECT_LT(dw, 1e-2);
    const double T_hat = 2 * std::numbers::pi / w_hat, h = f->step_s;
    const auto err = [&](int m) { return ch.of(f->deck[m]) - ch.of(tl::DeckAt(deck, tick * kTick + m * h)); };
    double e_T = 0.0;
    for (int m = 0; m * h <= T_hat + 1e-9; ++m) e_T = std::max(e_T, std::abs(err(m)));
    for (int m = 0; m < f->count; ++m) {
      const double bound = (e_T + ch.amp * dw * T_hat) / std::cos(w_hat * h / 2) + ch.amp * dw * m * h + 1e-12 * ch.amp;
      EXPECT_LE(std::abs(err(m)), bound) << "tau " << m * h;
      if (m == f->count - 1) {
        EXPECT_LT(bound, ch.worst_at_8s);
        std::printf("  channel %d: dw %.2e rad/s, E_T %.3g, error at 8 s %.3g, bound %.3g\n", ch.c, dw, e_T,
                    std::abs(err(m)), bound);
      }
    }
  }
}

TEST(DeckPredictor, ItsIndexIsTheFormulasAndItsSpellsFollowTheIndex) {
  // Limits the paper's deck crosses: 0.4 m/s of heave rate (it reaches 0.63) and 8 deg, so
  // the index 2.47 cos^2(pi t) + 0.78 sin^2(pi t) is quiet only near the heave's turns.
  const tl::DeckEstimator est = FedPapersDeck(60.0, false);
  tl::DeckPredictorParams pp;
  pp.enabled = true;
  pp.heave_rate_limit_mps = 0.4;
  pp.roll_limit_rad = pp.pitch_limit_rad = 8.0 * std::numbers::pi / 180;
  const tl::DeckPredictor predictor(pp, kTick);
  auto f = std::make_unique<tl::DeckForecast>();
  const tl::DeckMotionParams deck = tl::PaperDeckMotion();
  bool saw_quiet_now = false, saw_loud_now = false;
  for (long long tick = 3000; tick < 3100; tick += 5) {
    ASSERT_TRUE(predictor.Forecast(est, tick, f.get()));
    // The index of each point is the formula's on the deck forecast there, and close to
    // the true deck's (the forecast is within millimetres and hundredths of a degree).
    int first_loud = f->count, first_quiet = -1;
    for (int m = 0; m < f->count; ++m) {
      const tl::DeckState& d = f->deck[m];
      const double i = std::pow(d.v_NS_N[2] / 0.4, 2) + std::pow(d.euler_rad[0] / pp.roll_limit_rad, 2) +
                       std::pow(d.euler_rad[1] / pp.pitch_limit_rad, 2);
      EXPECT_NEAR(f->index[m], i, 1e-12 * (1 + i));
      EXPECT_NEAR(f->index[m], predictor.Index(tl::DeckAt(deck, tick * kTick + m * f->step_s)), 0.02);
      if (i > 1.0 && first_loud == f->count) first_loud = m;
      if (i <= 1.0 && first_quiet < 0) first_quiet = m;
    }
    // The spells: from now to the first point above the index, and to the first below it.
    EXPECT_DOUBLE_EQ(f->quiet_for_s, std::min(first_loud, f->count - 1) * f->step_s);
    EXPECT_DOUBLE_EQ(f->next_quiet_in_s, first_quiet < 0 ? -1.0 : first_quiet * f->step_s);
    saw_quiet_now = saw_quiet_now || f->quiet_for_s > 0.0;
    saw_loud_now = saw_loud_now || f->quiet_for_s == 0.0;
  }
  EXPECT_TRUE(saw_quiet_now && saw_loud_now) << "the limits are crossed within a period";
}

TEST(DeckPredictor, RefusesWhatItCannotDoNamingTheKey) {
  tl::DeckPredictorParams pp;
  pp.step_s = 0.03;  // not a whole number of 20 ms ticks
  EXPECT_THROW(
      {
        try {
          tl::DeckPredictor(pp, kTick);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("controller.deck_predictor.step_s"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  pp = {};
  pp.horizon_s = 41.0;  // 410 points of 0.1 s
  EXPECT_THROW(tl::DeckPredictor(pp, kTick), std::invalid_argument);
  const std::string bad = [] {
    try {
      tl::LoadScenario("paper", {"controller.deck_predictor.enabled=true", "controller.deck_predictor.update_s=0.05"});
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(bad.find("controller.deck_predictor.update_s"), std::string::npos) << bad;
}

TEST(DeckPredictor, InTheLoopItReportsItsErrorAndChangesNothingOfTheFlight) {
  // paper-robust with the predictor on: the same trajectory to the bit (it only reads the
  // deck estimator), and summary.json's deck_prediction: on the paper's deck in truth its
  // errors are small and grow with the horizon.
  const tl::Scenario off = tl::LoadScenario("paper-robust", {"sim.duration_s=30"});
  const tl::Scenario on =
      tl::LoadScenario("paper-robust", {"sim.duration_s=30", "controller.deck_predictor.enabled=true"});
  tl::MemorySink a, b;
  const tl::RunResult ra = tl::Simulate(off, &a), rb = tl::Simulate(on, &b);
  ASSERT_TRUE(ra.ok && rb.ok);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_EQ(a.rows[i].x, b.rows[i].x) << i;
    ASSERT_EQ(a.rows[i].u.tension_N, b.rows[i].u.tension_N) << i;
  }
  EXPECT_FALSE(ra.prediction.enabled);
  const tl::DeckPredictionStats& p = rb.prediction;
  ASSERT_TRUE(p.enabled);
  EXPECT_EQ(p.forecasts, 61);  // at 0, 0.5, ..., 30 s
  EXPECT_GT(p.valid, 40);
  ASSERT_EQ(p.horizons_s, (std::vector<double>{1.0, 2.0, 4.0, 8.0}));
  for (size_t j = 0; j < p.points.size(); ++j) {
    ASSERT_GT(p.samples[j], 0);
    const double heave_rms = std::sqrt(p.heave_sq[j] / p.samples[j]);
    const double roll_rms_deg = std::sqrt(p.roll_sq[j] / p.samples[j]) * 180 / std::numbers::pi;
    EXPECT_LT(heave_rms, 0.01) << p.horizons_s[j];
    EXPECT_LT(roll_rms_deg, 0.2) << p.horizons_s[j];
  }
  const std::string json = tl::SummaryJson(on, rb);
  EXPECT_NE(json.find("\"deck_prediction\""), std::string::npos);
  EXPECT_EQ(tl::SummaryJson(off, ra).find("\"deck_prediction\""), std::string::npos);
}

}  // namespace
