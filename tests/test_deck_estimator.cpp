// Unit tests of the deck-state estimator (tl/estimation/deck_estimator.h): parameter
// validation, exact and noisy paper deck (white and correlated position noise), a two-mode
// multisine deck, latency, dropout and staleness, the innovation gate and a lasting step,
// determinism, a static deck at the yaw seam, no allocation. Truth comes from tl::DeckAt;
// noise from a seeded std::mt19937_64 through tl::StandardNormalPair, so every figure
// replays exactly (the tests print them); bounds are the measured values with a margin
// (typically 1.5x), checked to hold for other seeds too.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tl/estimation/deck_estimator.h"
#include "tl/common/units.h"
#include "tl/sensors/sensor_channel.h"
#include "tl/ship/deck_motion.h"

#include "allocation_counter.h"

namespace {

constexpr double kPi = std::numbers::pi;
using tl::kRadPerDeg;
constexpr double kTick = 0.02;
using tl::DeckChannel;
using tl::DeckEstimator;
using tl::DeckEstimatorParams;
using tl::DeckState;
using tl::DeckUpdateStatus;
using tl::Vec3;

// Standard normals from a seeded engine, two per StandardNormalPair call.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double n0 = 0.0;
    tl::StandardNormalPair(&rng_, &n0, &spare_);
    has_spare_ = true;
    return n0;
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Root mean square of a stream, and its largest magnitude.
struct Rms {
  double sum2 = 0.0, max_abs = 0.0;
  long n = 0;
  void Add(double e) {
    sum2 += e * e;
    max_abs = std::max(max_abs, std::abs(e));
    ++n;
  }
  double value() const { return n > 0 ? std::sqrt(sum2 / n) : 0.0; }
};

// A simulated feed: 50 Hz x, y, z, roll, pitch and yaw every yaw_every ticks, each
// measured latency_ticks before the tick it is fused on, with white noise and (on x, y, z)
// a slow ~1 cm bias (period 200 s). Roll/pitch samples measured in [drop_from, drop_to)
// are lost.
struct Feed {
  tl::DeckMotionParams deck = tl::PaperDeckMotion();
  DeckEstimatorParams est;
  double duration_s = 20.0;
  double pos_sigma_m = 0.015;
  double pos_bias_m = 0.0;
  double pos_colored_sigma_m = 0.0;  // first-order Gauss-Markov noise on x, y, z (1 sigma)
  double pos_colored_tau_s = 1.0;    // its correlation time
  double att_sigma_rad = 0.1 * kRadPerDeg;
  double yaw_sigma_rad = 0.1 * kRadPerDeg;
  int yaw_every = 5;
  int latency_ticks = 0;
  long long drop_from = -1, drop_to = -1;
  std::uint64_t seed = 1;
};

// What a test sees on each tick: the estimator after that tick's samples, its prediction at
// the tick, the truth (with the position bias added to p, which no filter can remove).
using Observer = std::function<void(long long tick, const DeckEstimator& f, const DeckState& est,
                                    const DeckState& truth, const DeckState& truth_biased)>;

Vec3 Bias(const Feed& feed, double t_s) {
  return feed.pos_bias_m * Vec3(std::sin(2.0 * kPi * t_s / 200.0 + 0.3),
                                std::sin(2.0 * kPi * t_s / 200.0 + 2.0),
                                std::sin(2.0 * kPi * t_s / 200.0 + 4.0));
}

void RunFeed(const Feed& feed, DeckEstimator* f, const Observer& observe) {
  Normal noise(feed.seed);
  const long long n_ticks = std::llround(feed.duration_s / kTick);
  const double gm_a = std::exp(-kTick / feed.pos_colored_tau_s);
  Vec3 colored = Vec3::Zero();
  for (long long k = 0; k <= n_ticks; ++k) {
    // Samples measured latency_ticks ago.
    const long long m = k - feed.latency_ticks;
    if (m >= 0) {
      const double tm = m * kTick;
      const DeckState d = tl::DeckAt(feed.deck, tm);
      if (feed.pos_colored_sigma_m > 0.0) {
        for (int a = 0; a < 3; ++a) {
          colored[a] = gm_a * colored[a] +
                       feed.pos_colored_sigma_m * std::sqrt(1.0 - gm_a * gm_a) * noise();
        }
      }
      const Vec3 p = d.p_NS_N + Bias(feed, tm) + colored;
      // Gate rejections are this harness's data, counted by the filter's health; the tests
      // below judge the estimates, so the per-sample statuses are not needed here.
      for (int a = 0; a < 3; ++a) {
        (void)f->Update(static_cast<DeckChannel>(tl::kDeckX + a), m, p[a] + feed.pos_sigma_m * noise());
      }
      const bool dropped = m >= feed.drop_from && m < feed.drop_to;
      const double nr = noise(), np = noise();
      if (!dropped) {
        (void)f->Update(tl::kDeckRoll, m, d.euler_rad[0] + feed.att_sigma_rad * nr);
        (void)f->Update(tl::kDeckPitch, m, d.euler_rad[1] + feed.att_sigma_rad * np);
      }
      if (m % feed.yaw_every == 0) {
        (void)f->Update(tl::kDeckYaw, m, d.euler_rad[2] + feed.yaw_sigma_rad * noise());
      }
    }
    // Prediction at the current tick.
    DeckState est;
    (void)f->Predict(k, &est);
    DeckState truth = tl::DeckAt(feed.deck, k * kTick);
    DeckState biased = truth;
    biased.p_NS_N += Bias(feed, k * kTick);
    observe(k, *f, est, truth, biased);
  }
}

// RMS errors of every output over ticks >= from_tick.
struct Errors {
  Rms pos[3], vel[3], acc[3], eul[3], rate[3], eacc[3];
};

Observer Collect(Errors* e, long long from_tick) {
  return [e, from_tick](long long k, const DeckEstimator&, const DeckState& est,
                        const DeckState& truth, const DeckState& biased) {
    if (k < from_tick) return;
    for (int a = 0; a < 3; ++a) {
      e->pos[a].Add(est.p_NS_N[a] - biased.p_NS_N[a]);
      e->vel[a].Add(est.v_NS_N[a] - truth.v_NS_N[a]);
      e->acc[a].Add(est.a_NS_N[a] - truth.a_NS_N[a]);
      e->eul[a].Add(tl::WrapAngle(est.euler_rad[a] - truth.euler_rad[a]));
      e->rate[a].Add(est.euler_rate_radps[a] - truth.euler_rate_radps[a]);
      e->eacc[a].Add(est.euler_acc_radps2[a] - truth.euler_acc_radps2[a]);
    }
  };
}

void Print(const char* name, const Errors& e) {
  std::printf(
      "[%s] RMS: z %.2f mm, vz %.2f mm/s, az %.1f mm/s^2 | roll %.4f deg, pitch %.4f deg, "
      "roll rate %.4f deg/s, roll acc %.3f deg/s^2 | x %.2f mm, yaw %.4f deg\n",
      name, 1e3 * e.pos[2].value(), 1e3 * e.vel[2].value(), 1e3 * e.acc[2].value(),
      e.eul[0].value() / kRadPerDeg, e.eul[1].value() / kRadPerDeg, e.rate[0].value() / kRadPerDeg,
      e.eacc[0].value() / kRadPerDeg, 1e3 * e.pos[0].value(), e.eul[2].value() / kRadPerDeg);
}

// The multisine deck of the tests: two lines per degree of freedom, each dof its own.
tl::DeckMotionParams MultisineDeck() {
  tl::DeckMotionParams d;
  d.kind = tl::DeckKind::kMultisine;
  d.terms[tl::kSurge] = {{0.1, 0.1, 0.0}, {0.03, 0.23, 0.5}};
  d.terms[tl::kSway] = {{0.15, 0.12, 0.2}, {0.05, 0.3, 1.1}};
  d.terms[tl::kHeave] = {{0.3, 0.1, 0.0}, {0.1, 0.23, 1.0}};
  d.terms[tl::kRoll] = {{4.0 * kRadPerDeg, 0.12, 0.0}, {1.5 * kRadPerDeg, 0.3, 0.7}};
  d.terms[tl::kPitch] = {{2.0 * kRadPerDeg, 0.15, 0.4}, {0.7 * kRadPerDeg, 0.35, 2.0}};
  d.terms[tl::kYaw] = {{1.0 * kRadPerDeg, 0.05, 0.0}, {0.3 * kRadPerDeg, 0.13, 0.3}};
  return d;
}

DeckEstimatorParams OneMode(double freq_guess_radps) {
  DeckEstimatorParams p;
  p.tick_s = kTick;
  p.num_modes = 1;
  p.initial_freq_radps = {freq_guess_radps, 1.0, 1.0};
  return p;
}

// The first tick from which a condition holds for good (-1: it does not hold at the end).
struct Convergence {
  long long since = -1;
  void Add(long long k, bool ok) {
    if (!ok) since = -1;
    else if (since < 0) since = k;
  }
};

// ---------------------------------------------------------------------------------------

TEST(DeckEstimator, ValidateNamesEveryBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    std::function<void(DeckEstimatorParams*)> spoil;
  };
  const Case cases[] = {
      {"tick_s", [](DeckEstimatorParams* p) { p->tick_s = 0.0; }},
      {"tick_s", [nan](DeckEstimatorParams* p) { p->tick_s = nan; }},
      {"num_modes", [](DeckEstimatorParams* p) { p->num_modes = 0; }},
      {"num_modes", [](DeckEstimatorParams* p) { p->num_modes = 4; }},
      {"initial_freq_radps[0]", [](DeckEstimatorParams* p) { p->initial_freq_radps[0] = 0.1; }},
      {"initial_freq_radps[1]",
       [](DeckEstimatorParams* p) { p->num_modes = 2, p->initial_freq_radps[1] = 13.0; }},
      {"initial_freq_radps[1]",
       [](DeckEstimatorParams* p) { p->num_modes = 2, p->initial_freq_radps = {3.0, 3.3, 6.0}; }},
      {"initial_freq_radps[2]", [nan](DeckEstimatorParams* p) { p->initial_freq_radps[2] = nan; }},
      {"min_freq_radps", [](DeckEstimatorParams* p) { p->min_freq_radps = 0.0; }},
      {"max_freq_radps", [](DeckEstimatorParams* p) { p->max_freq_radps = 0.2; }},
      {"max_freq_radps",
       [](DeckEstimatorParams* p) { p->max_freq_radps = std::numeric_limits<double>::infinity(); }},
      {"meas_sigma[3]", [](DeckEstimatorParams* p) { p->meas_sigma[3] = 0.0; }},
      {"amplitude_sigma[5]", [](DeckEstimatorParams* p) { p->amplitude_sigma[5] = -1.0; }},
      {"mode_accel_psd[0]", [](DeckEstimatorParams* p) { p->mode_accel_psd[0] = -0.1; }},
      {"level_walk[2]", [nan](DeckEstimatorParams* p) { p->level_walk[2] = nan; }},
      {"freq_walk_radps_per_sqrt_s",
       [](DeckEstimatorParams* p) { p->freq_walk_radps_per_sqrt_s = -1e-3; }},
      {"gate_sigma", [](DeckEstimatorParams* p) { p->gate_sigma = 0.0; }},
      {"max_coast_s", [](DeckEstimatorParams* p) { p->max_coast_s = -1.0; }},
      {"warmup_samples", [](DeckEstimatorParams* p) { p->warmup_samples = 0; }},
  };
  EXPECT_NO_THROW(DeckEstimatorParams().Validate());
  for (const Case& c : cases) {
    DeckEstimatorParams p;
    c.spoil(&p);
    try {
      DeckEstimator f(p);
      ADD_FAILURE() << c.field << ": no throw";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(std::string("DeckEstimatorParams.") + c.field + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(", got "), std::string::npos) << what;
    }
  }
}

// Statuses, Predict before any sample, frequency_radps out of range.
TEST(DeckEstimator, StatusesAndEmptyEstimator) {
  DeckEstimator f(OneMode(3.0));
  DeckState d;
  d.p_NS_N = Vec3::Ones();
  EXPECT_FALSE(f.Predict(10, &d));
  EXPECT_EQ(d.p_NS_N, Vec3::Zero());
  EXPECT_FALSE(f.health(10).initialised);
  EXPECT_EQ(f.health(10).stale_channels, tl::kNumDeckChannels);
  EXPECT_EQ(f.frequency_radps(tl::kDeckZ, 0), 3.0);
  EXPECT_TRUE(std::isnan(f.frequency_radps(tl::kDeckZ, 1)));
  EXPECT_EQ(f.Update(tl::kDeckZ, 5, std::nan("")), DeckUpdateStatus::kNonFinite);
  EXPECT_EQ(f.Update(tl::kDeckZ, 5, 0.1), DeckUpdateStatus::kFused);
  EXPECT_EQ(f.Update(tl::kDeckZ, 4, 0.1), DeckUpdateStatus::kStale);
  EXPECT_EQ(f.Update(tl::kDeckZ, 5, 0.1), DeckUpdateStatus::kFused);  // same tick is fine
  EXPECT_FALSE(f.Predict(6, &d));  // other channels not fused yet
  EXPECT_NEAR(d.p_NS_N.z(), 0.1, 1e-12);
  EXPECT_STREQ(tl::ToString(DeckUpdateStatus::kRejected), "rejected");
}

// Test 2: noise-free paper deck from a guess 5% off. Errors after convergence are those of
// the process noise's gain on rounding: tiny.
TEST(DeckEstimator, ExactSinusoidConvergesToTheTruth) {
  Feed feed;
  feed.est = OneMode(3.0);
  feed.pos_sigma_m = feed.att_sigma_rad = feed.yaw_sigma_rad = 0.0;
  feed.duration_s = 30.0;
  DeckEstimator f(feed.est);
  Errors e;
  RunFeed(feed, &f, Collect(&e, std::llround(20.0 / kTick)));
  Print("exact", e);
  std::printf("[exact] max |err| z %.2e m, vz %.2e m/s, az %.2e m/s^2, roll %.2e rad, "
              "roll rate %.2e rad/s, roll acc %.2e rad/s^2; omega - pi: z %.1e roll %.1e\n",
              e.pos[2].max_abs, e.vel[2].max_abs, e.acc[2].max_abs, e.eul[0].max_abs,
              e.rate[0].max_abs, e.eacc[0].max_abs, f.frequency_radps(tl::kDeckZ, 0) - kPi,
              f.frequency_radps(tl::kDeckRoll, 0) - kPi);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(e.pos[a].max_abs, 1e-5) << a;
    EXPECT_LT(e.vel[a].max_abs, 1e-4) << a;
    EXPECT_LT(e.acc[a].max_abs, 1e-3) << a;
    EXPECT_LT(e.eul[a].max_abs, 1e-6) << a;
    EXPECT_LT(e.rate[a].max_abs, 1e-5) << a;
    EXPECT_LT(e.eacc[a].max_abs, 1e-4) << a;
  }
  for (DeckChannel c : {tl::kDeckZ, tl::kDeckRoll, tl::kDeckPitch}) {
    EXPECT_NEAR(f.frequency_radps(c, 0), kPi, 1e-3) << c;
  }
  EXPECT_TRUE(f.health(std::llround(30.0 / kTick)).healthy);
}

// Test 3: the paper's deck with realistic noise (1.5 cm position with a ~1 cm slow bias,
// 0.1 deg attitude), frequency guess 2.4 rad/s (24 % low).
TEST(DeckEstimator, PaperDeckWithNoise) {
  Feed feed;
  feed.est = OneMode(2.4);
  feed.pos_bias_m = 0.01;
  feed.duration_s = 40.0;
  DeckEstimator f(feed.est);
  Errors e;
  const Observer collect = Collect(&e, std::llround(10.0 / kTick));
  Convergence conv;
  long long healthy_since = -1;
  double worst_freq_err = 0.0;
  RunFeed(feed, &f, [&](long long k, const DeckEstimator& est, const DeckState& d,
                        const DeckState& truth, const DeckState& biased) {
    collect(k, est, d, truth, biased);
    double err = 0.0;
    for (DeckChannel c : {tl::kDeckZ, tl::kDeckRoll, tl::kDeckPitch}) {
      err = std::max(err, std::abs(est.frequency_radps(c, 0) - kPi));
    }
    conv.Add(k, err < 0.01 * kPi);
    if (k * kTick >= 10.0) worst_freq_err = std::max(worst_freq_err, err);
    if (healthy_since < 0 && est.health(k).healthy) healthy_since = k;
  });
  Print("paper", e);
  std::printf("[paper] frequencies within 1%% for good from %.2f s, worst |omega - pi| after "
              "10 s %.4f rad/s, healthy from %.2f s\n",
              conv.since * kTick, worst_freq_err, healthy_since * kTick);
  EXPECT_LT(e.eul[0].value(), 0.035 * kRadPerDeg);
  EXPECT_LT(e.eul[1].value(), 0.035 * kRadPerDeg);
  EXPECT_LT(e.eul[0].max_abs, 0.15 * kRadPerDeg);
  EXPECT_LT(e.rate[0].value(), 0.1 * kRadPerDeg);
  EXPECT_LT(e.eacc[0].value(), 0.3 * kRadPerDeg);
  EXPECT_LT(e.pos[2].value(), 0.004);
  EXPECT_LT(e.vel[2].value(), 0.01);
  EXPECT_LT(e.acc[2].value(), 0.03);
  EXPECT_LT(e.pos[0].value(), 0.004);      // x: constant 0 plus the bias
  EXPECT_LT(e.eul[2].value(), 0.04 * kRadPerDeg);  // yaw: constant 0 at 10 Hz
  EXPECT_GE(conv.since, 0);
  EXPECT_LT(conv.since * kTick, 6.0);
  EXPECT_LT(worst_freq_err, 0.02);
  EXPECT_GE(healthy_since, 0);
  EXPECT_LT(healthy_since * kTick, 6.0);
}

// Test 3b: the E14 loop closure inherits the helicopter position estimate's error, which is
// correlated in time: 1 cm of first-order Gauss-Markov noise (1 s) on top of the white
// noise and the bias. It reaches the estimate (as a slow error, no filter can tell it from
// deck motion) but triggers no rejection and keeps the filter healthy.
TEST(DeckEstimator, PaperDeckWithCorrelatedPositionNoise) {
  Feed feed;
  feed.est = OneMode(2.4);
  feed.pos_bias_m = 0.01;
  feed.pos_colored_sigma_m = 0.01;
  feed.duration_s = 60.0;
  DeckEstimator f(feed.est);
  Errors e;
  bool healthy = true;
  const Observer collect = Collect(&e, std::llround(10.0 / kTick));
  RunFeed(feed, &f, [&](long long k, const DeckEstimator& est, const DeckState& d,
                        const DeckState& truth, const DeckState& biased) {
    collect(k, est, d, truth, biased);
    if (k * kTick >= 10.0) healthy = healthy && est.health(k).healthy;
  });
  Print("correlated", e);
  EXPECT_LT(e.pos[2].value(), 0.011);
  EXPECT_LT(e.vel[2].value(), 0.026);
  EXPECT_LT(e.acc[2].value(), 0.075);
  EXPECT_NEAR(f.frequency_radps(tl::kDeckZ, 0), kPi, 0.02);
  EXPECT_EQ(f.health(0).rejected, 0);
  EXPECT_TRUE(healthy);
}

// Test 4: the two-line multisine deck, two modes. The guesses are shared by all channels,
// so each channel is run with its own: 25 % above its low line and 25 % below its high one.
TEST(DeckEstimator, MultisineDeckTwoModes) {
  struct Bound {
    DeckChannel c;
    double value, rate, acc;  // RMS bounds over 150-300 s (m or rad, per s, per s^2)
    double conv_s;            // both frequencies within 3 % for good before this time
    double late_err;          // bound on the relative frequency errors over 200-300 s
  };
  // About 1.5 times the measured figures (printed below). The heading's weak line (0.3 deg
  // at 10 Hz under 0.1 deg noise) is learnt slowly and wanders by a few per cent.
  const Bound bounds[] = {
      {tl::kDeckX, 0.005, 0.0065, 0.0045, 170.0, 0.025},
      {tl::kDeckY, 0.005, 0.007, 0.008, 60.0, 0.025},
      {tl::kDeckZ, 0.005, 0.008, 0.0055, 60.0, 0.025},
      {tl::kDeckRoll, 0.04 * kRadPerDeg, 0.08 * kRadPerDeg, 0.07 * kRadPerDeg, 60.0, 0.025},
      {tl::kDeckPitch, 0.04 * kRadPerDeg, 0.075 * kRadPerDeg, 0.08 * kRadPerDeg, 40.0, 0.025},
      {tl::kDeckYaw, 0.07 * kRadPerDeg, 0.08 * kRadPerDeg, 0.025 * kRadPerDeg, 1e9, 0.06},
  };
  for (const Bound& b : bounds) {
    Feed feed;
    feed.deck = MultisineDeck();
    feed.pos_bias_m = 0.01;
    feed.duration_s = 300.0;
    const auto& terms = feed.deck.terms[b.c];
    const double w1 = 2.0 * kPi * terms[0].freq_hz, w2 = 2.0 * kPi * terms[1].freq_hz;
    feed.est = OneMode(1.25 * w1);
    feed.est.num_modes = 2;
    feed.est.initial_freq_radps[1] = 0.75 * w2;
    DeckEstimator f(feed.est);
    Errors e;
    const Observer collect = Collect(&e, std::llround(150.0 / kTick));
    Convergence conv;
    double late_err = 0.0;  // worst relative frequency error over 200-300 s
    RunFeed(feed, &f, [&](long long k, const DeckEstimator& est, const DeckState& d,
                          const DeckState& truth, const DeckState& biased) {
      collect(k, est, d, truth, biased);
      const double e1 = std::abs(est.frequency_radps(b.c, 0) / w1 - 1.0);
      const double e2 = std::abs(est.frequency_radps(b.c, 1) / w2 - 1.0);
      conv.Add(k, std::max(e1, e2) < 0.03);
      if (k * kTick >= 200.0) late_err = std::max({late_err, e1, e2});
    });
    const int a = b.c < 3 ? b.c : b.c - 3;
    const Rms& value = b.c < 3 ? e.pos[a] : e.eul[a];
    const Rms& rate = b.c < 3 ? e.vel[a] : e.rate[a];
    const Rms& acc = b.c < 3 ? e.acc[a] : e.eacc[a];
    const double unit = b.c < 3 ? 1e3 : 1.0 / kRadPerDeg;
    std::printf("[multisine] channel %d: RMS value %.4f, rate %.4f, acc %.4f (%s) over "
                "150-300 s; omega %.4f/%.4f vs %.4f/%.4f, within 3%% for good from %.0f s, "
                "worst over 200-300 s %.2f %%\n",
                b.c, unit * value.value(), unit * rate.value(), unit * acc.value(),
                b.c < 3 ? "mm" : "deg", f.frequency_radps(b.c, 0), f.frequency_radps(b.c, 1), w1,
                w2, conv.since * kTick, 100.0 * late_err);
    EXPECT_LT(value.value(), b.value) << b.c;
    EXPECT_LT(rate.value(), b.rate) << b.c;
    EXPECT_LT(acc.value(), b.acc) << b.c;
    if (b.conv_s < 1e9) {
      EXPECT_GE(conv.since, 0) << b.c;
      EXPECT_LT(conv.since * kTick, b.conv_s) << b.c;
    }
    EXPECT_LT(late_err, b.late_err) << b.c;
  }
}

// Misconfigured modes stay bounded: on the paper deck a second mode with no line to track
// (guess 5 rad/s); on the multisine deck a single mode for two lines each.
TEST(DeckEstimator, MisconfiguredModesStayBounded) {
  Errors spare, single;
  Feed feed;
  feed.est = OneMode(2.4);
  feed.est.num_modes = 2;
  feed.est.initial_freq_radps[1] = 5.0;
  feed.pos_bias_m = 0.01;
  feed.duration_s = 60.0;
  double spare_freq = 0.0;
  {
    DeckEstimator f(feed.est);
    RunFeed(feed, &f, Collect(&spare, std::llround(20.0 / kTick)));
    // One of the two modes takes the line (either may, depending on the noise).
    spare_freq = f.frequency_radps(tl::kDeckRoll, 0);
    const double other = f.frequency_radps(tl::kDeckRoll, 1);
    if (std::abs(other - kPi) < std::abs(spare_freq - kPi)) spare_freq = other;
  }
  Print("spare mode", spare);
  feed.deck = MultisineDeck();
  feed.est = OneMode(1.0);
  feed.duration_s = 200.0;
  {
    DeckEstimator f(feed.est);
    RunFeed(feed, &f, Collect(&single, std::llround(100.0 / kTick)));
  }
  Print("one mode, two lines", single);
  EXPECT_LT(spare.eul[0].value(), 0.04 * kRadPerDeg);
  EXPECT_LT(spare.eacc[0].value(), 1.0 * kRadPerDeg);
  EXPECT_LT(spare.pos[2].value(), 0.005);
  EXPECT_LT(spare.acc[2].value(), 0.1);
  EXPECT_NEAR(spare_freq, kPi, 0.03);  // the mode on the line
  EXPECT_LT(single.eul[0].value(), 0.25 * kRadPerDeg);  // 0.33 deg without covariance inflation
  EXPECT_LT(single.eacc[0].value(), 8.0 * kRadPerDeg);
  EXPECT_LT(single.pos[2].value(), 0.05);
  EXPECT_LT(single.acc[2].value(), 0.3);
}

// Test 5: samples measured 5 ticks before the tick they are fused on: the estimate at the
// fusion tick is predicted forward and nearly as good as with no latency.
TEST(DeckEstimator, LatencyIsPredictedThrough) {
  double roll[2], z[2], roll_acc[2];
  for (int i = 0; i < 2; ++i) {
    Feed feed;
    feed.est = OneMode(2.4);
    feed.pos_bias_m = 0.01;
    feed.latency_ticks = i == 0 ? 0 : 5;
    feed.duration_s = 40.0;
    DeckEstimator f(feed.est);
    Errors e;
    RunFeed(feed, &f, Collect(&e, std::llround(10.0 / kTick)));
    roll[i] = e.eul[0].value();
    z[i] = e.pos[2].value();
    roll_acc[i] = e.eacc[0].value();
  }
  std::printf("[latency] RMS at the fusion tick, 0 vs 5 ticks late: roll %.4f vs %.4f deg, "
              "z %.2f vs %.2f mm, roll acc %.3f vs %.3f deg/s^2\n",
              roll[0] / kRadPerDeg, roll[1] / kRadPerDeg, 1e3 * z[0], 1e3 * z[1], roll_acc[0] / kRadPerDeg,
              roll_acc[1] / kRadPerDeg);
  EXPECT_LT(roll[1], 1.25 * roll[0]);
  EXPECT_LT(z[1], 1.25 * z[0]);
  EXPECT_LT(roll_acc[1], 1.25 * roll_acc[0]);
  EXPECT_LT(roll[1], 0.035 * kRadPerDeg);
}

// Test 6: roll/pitch samples stop for 4 s after convergence. The closed-form prediction
// coasts; health reports the coast, then staleness past max_coast_s, then recovers.
TEST(DeckEstimator, DropoutCoastsThenGoesStaleThenRecovers) {
  Feed feed;
  feed.est = OneMode(2.4);
  feed.pos_bias_m = 0.01;
  feed.duration_s = 40.0;
  const long long drop_from = std::llround(20.0 / kTick), drop_to = std::llround(24.0 / kTick);
  feed.drop_from = drop_from;
  feed.drop_to = drop_to;
  DeckEstimator f(feed.est);
  double gap_err_2s = 0.0, gap_err_4s = 0.0, after_err = 0.0;
  double coast_at_2s = 0.0;
  bool healthy_at_2s = false, healthy_at_2_9s = true, healthy_at_3_1s = true;
  int stale_at_3_1s = 0;
  long long healthy_again = -1;
  RunFeed(feed, &f, [&](long long k, const DeckEstimator& est, const DeckState& d,
                        const DeckState& truth, const DeckState&) {
    const double err = std::max(std::abs(d.euler_rad[0] - truth.euler_rad[0]),
                                std::abs(d.euler_rad[1] - truth.euler_rad[1]));
    const tl::DeckEstimatorHealth h = est.health(k);
    if (k >= drop_from && k < drop_from + 100) gap_err_2s = std::max(gap_err_2s, err);
    if (k >= drop_from && k < drop_to) gap_err_4s = std::max(gap_err_4s, err);
    if (k >= drop_to + 50) after_err = std::max(after_err, err);
    if (k == drop_from + 100) coast_at_2s = h.max_coast_s, healthy_at_2s = h.healthy;
    if (k == drop_from + 145) healthy_at_2_9s = h.healthy;
    if (k == drop_from + 155) healthy_at_3_1s = h.healthy, stale_at_3_1s = h.stale_channels;
    if (k >= drop_to && healthy_again < 0 && h.healthy) healthy_again = k;
  });
  std::printf("[dropout] max roll/pitch error: first 2 s of the gap %.4f deg, 4 s %.4f deg, "
              "from 1 s after it %.4f deg; coast at 2 s %.2f s; healthy again %.2f s after\n",
              gap_err_2s / kRadPerDeg, gap_err_4s / kRadPerDeg, after_err / kRadPerDeg, coast_at_2s,
              (healthy_again - drop_to) * kTick);
  // Seeds 1-12 give at most 0.085 deg (2 s), 0.14 deg (4 s) and 0.085 deg (after).
  EXPECT_LT(gap_err_2s, 0.15 * kRadPerDeg);
  EXPECT_LT(gap_err_4s, 0.25 * kRadPerDeg);
  EXPECT_LT(after_err, 0.12 * kRadPerDeg);
  EXPECT_NEAR(coast_at_2s, 2.02, 1e-9);  // last fused roll/pitch sample at tick drop_from - 1
  EXPECT_TRUE(healthy_at_2s);
  EXPECT_TRUE(healthy_at_2_9s);
  EXPECT_FALSE(healthy_at_3_1s);
  EXPECT_EQ(stale_at_3_1s, 2);
  EXPECT_GE(healthy_again, drop_to);
  EXPECT_LT((healthy_again - drop_to) * kTick, 0.1);
}

// Test 7: one 1 m outlier in z after warm-up is rejected and leaves the estimate as if the
// sample had not come (not bit for bit: it still enters the innovation averages that
// drive inflation); before warm-up the gate is not applied.
TEST(DeckEstimator, GateRejectsAnOutlier) {
  const tl::DeckMotionParams deck = tl::PaperDeckMotion();
  const long long outlier_tick = std::llround(20.0 / kTick);
  DeckEstimator with(OneMode(2.4)), without(OneMode(2.4));
  Normal noise(7);
  double diff_p = 0.0, diff_v = 0.0, diff_a = 0.0;
  DeckUpdateStatus status = DeckUpdateStatus::kFused;
  for (long long k = 0; k <= std::llround(30.0 / kTick); ++k) {
    const DeckState d = tl::DeckAt(deck, k * kTick);
    const double z = d.p_NS_N.z() + 0.015 * noise();
    if (k == outlier_tick) {
      status = with.Update(tl::kDeckZ, k, z + 1.0);
    } else {
      (void)with.Update(tl::kDeckZ, k, z);
      (void)without.Update(tl::kDeckZ, k, z);
    }
    DeckState a, b;
    (void)with.Predict(k, &a);
    (void)without.Predict(k, &b);
    diff_p = std::max(diff_p, std::abs(a.p_NS_N.z() - b.p_NS_N.z()));
    diff_v = std::max(diff_v, std::abs(a.v_NS_N.z() - b.v_NS_N.z()));
    diff_a = std::max(diff_a, std::abs(a.a_NS_N.z() - b.a_NS_N.z()));
  }
  std::printf("[gate] largest difference to the run without the sample: z %.3g mm, "
              "vz %.3g mm/s, az %.3g mm/s^2\n", 1e3 * diff_p, 1e3 * diff_v, 1e3 * diff_a);
  EXPECT_EQ(status, DeckUpdateStatus::kRejected);
  EXPECT_EQ(with.health(outlier_tick).rejected, 1);
  EXPECT_EQ(without.health(outlier_tick).rejected, 0);
  // Noise seeds 7-26: exactly 0 in 19, at most 0.04 mm, 0.07 mm/s, 0.3 mm/s^2 (the filter's
  // own RMS errors are 2.4 mm, 7 mm/s, 21 mm/s^2).
  EXPECT_LT(diff_p, 0.0005);
  EXPECT_LT(diff_v, 0.001);
  EXPECT_LT(diff_a, 0.003);
  // Before warm-up the same outlier is fused.
  DeckEstimator early(OneMode(2.4));
  for (long long k = 0; k < 10; ++k) (void)early.Update(tl::kDeckZ, k, 0.0);
  EXPECT_EQ(early.Update(tl::kDeckZ, 10, 1.0), DeckUpdateStatus::kFused);
  EXPECT_EQ(early.health(10).rejected, 0);
}

// A lasting step (the z samples jump by 0.3 m and stay) is not an outlier: after a few
// rejections the gate opens, the covariance is inflated and the estimate follows, keeping
// its frequency.
TEST(DeckEstimator, LastingStepIsFollowed) {
  const tl::DeckMotionParams deck = tl::PaperDeckMotion();
  const long long step_tick = std::llround(20.0 / kTick);
  DeckEstimator f(OneMode(2.4));
  Normal noise(11);
  double err_after = 0.0, worst_freq_err = 0.0;
  for (long long k = 0; k <= std::llround(30.0 / kTick); ++k) {
    const double z = tl::DeckAt(deck, k * kTick).p_NS_N.z() + (k >= step_tick ? 0.3 : 0.0);
    (void)f.Update(tl::kDeckZ, k, z + 0.015 * noise());
    DeckState d;
    (void)f.Predict(k, &d);
    if (k >= step_tick + 25) err_after = std::max(err_after, std::abs(d.p_NS_N.z() - z));
    if (k >= step_tick) {
      worst_freq_err = std::max(worst_freq_err, std::abs(f.frequency_radps(tl::kDeckZ, 0) - kPi));
    }
  }
  const long long rejected = f.health(0).rejected;
  std::printf("[step] %lld samples rejected; max |z err| from 0.5 s after the step %.2f mm; "
              "worst |omega - pi| after it %.4f rad/s\n",
              rejected, 1e3 * err_after, worst_freq_err);
  EXPECT_GE(rejected, 1);
  EXPECT_LE(rejected, 5);
  EXPECT_LT(err_after, 0.012);
  EXPECT_LT(worst_freq_err, 0.05);
}

// Test 8a: the same inputs give bit-identical outputs.
TEST(DeckEstimator, Deterministic) {
  Feed feed;
  feed.deck = MultisineDeck();
  feed.est = OneMode(0.8);
  feed.est.num_modes = 2;
  feed.est.initial_freq_radps[1] = 1.6;
  feed.pos_bias_m = 0.01;
  feed.latency_ticks = 3;
  feed.duration_s = 30.0;
  std::vector<DeckState> runs[2];
  for (auto& run : runs) {
    DeckEstimator f(feed.est);
    RunFeed(feed, &f, [&run](long long, const DeckEstimator&, const DeckState& d,
                             const DeckState&, const DeckState&) { run.push_back(d); });
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  int mismatches = 0;
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    mismatches += std::memcmp(&runs[0][i], &runs[1][i], sizeof(DeckState)) != 0;
  }
  EXPECT_EQ(mismatches, 0);
}

// Test 8b: a static deck away from the origin, yaw at the +-pi seam, two modes: the
// estimate is the constants to within the filtered noise, the frequencies stay in range,
// nothing goes non-finite and the filter stays healthy.
TEST(DeckEstimator, StaticDeckAtTheYawSeam) {
  const std::array<double, tl::kNumDeckChannels> value{10.0, -5.0, 3.0, 0.02, -0.01, kPi - 0.001};
  const std::array<double, tl::kNumDeckChannels> sigma{0.015, 0.015, 0.015,
                                                       0.1 * kRadPerDeg, 0.1 * kRadPerDeg, 0.1 * kRadPerDeg};
  DeckEstimatorParams p = OneMode(3.0);
  p.num_modes = 2;
  p.initial_freq_radps[1] = 1.0;
  DeckEstimator f(p);
  Normal noise(3);
  Rms err[tl::kNumDeckChannels], rate[tl::kNumDeckChannels];
  bool finite = true, in_range = true;
  for (long long k = 0; k <= std::llround(120.0 / kTick); ++k) {
    for (int c = 0; c < tl::kNumDeckChannels; ++c) {
      if (c == tl::kDeckYaw && k % 5 != 0) continue;
      const double v = value[c] + sigma[c] * noise();
      (void)f.Update(static_cast<DeckChannel>(c), k, c == tl::kDeckYaw ? tl::WrapAngle(v) : v);
      for (int i = 0; i < 2; ++i) {
        const double w = f.frequency_radps(static_cast<DeckChannel>(c), i);
        in_range = in_range && w >= p.min_freq_radps && w <= p.max_freq_radps;
      }
    }
    DeckState d;
    (void)f.Predict(k, &d);
    finite = finite && d.p_NS_N.allFinite() && d.v_NS_N.allFinite() && d.a_NS_N.allFinite() &&
             d.euler_rad.allFinite() && d.euler_rate_radps.allFinite() &&
             d.euler_acc_radps2.allFinite();
    if (k * kTick < 10.0) continue;
    for (int a = 0; a < 3; ++a) {
      err[a].Add(d.p_NS_N[a] - value[a]);
      err[3 + a].Add(tl::WrapAngle(d.euler_rad[a] - value[3 + a]));
      rate[a].Add(d.v_NS_N[a]);
      rate[3 + a].Add(d.euler_rate_radps[a]);
    }
  }
  std::printf("[static] RMS error after 10 s: x %.2f y %.2f z %.2f mm, roll %.4f pitch %.4f "
              "yaw %.4f deg; RMS rate vz %.2f mm/s, yaw %.4f deg/s; max |yaw err| %.4f deg\n",
              1e3 * err[0].value(), 1e3 * err[1].value(), 1e3 * err[2].value(),
              err[3].value() / kRadPerDeg, err[4].value() / kRadPerDeg, err[5].value() / kRadPerDeg,
              1e3 * rate[2].value(), rate[5].value() / kRadPerDeg, err[5].max_abs / kRadPerDeg);
  EXPECT_TRUE(finite);
  EXPECT_TRUE(in_range);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(err[a].value(), 0.004) << a;
    EXPECT_LT(rate[a].value(), 0.01) << a;
    EXPECT_LT(err[3 + a].value(), 0.04 * kRadPerDeg) << a;
    EXPECT_LT(rate[3 + a].value(), 0.1 * kRadPerDeg) << a;
  }
  EXPECT_LT(err[5].max_abs, 0.2 * kRadPerDeg);  // no excursion at the seam
  EXPECT_TRUE(f.health(std::llround(120.0 / kTick)).healthy);
}

// Update, Predict and health allocate nothing.
TEST(DeckEstimator, StepsAllocateNothing) {
  ASSERT_EQ(tl::testing::SelfCheckAllocations(), 1);
  DeckEstimatorParams p = OneMode(2.4);
  p.num_modes = 3;
  p.initial_freq_radps = {2.4, 1.0, 6.0};
  DeckEstimator f(p);
  const tl::DeckMotionParams deck = tl::PaperDeckMotion();
  std::vector<DeckState> truth;
  for (long long k = 0; k < 500; ++k) truth.push_back(tl::DeckAt(deck, k * kTick));
  DeckState d;
  const long n = tl::testing::AllocationsDuring([&] {
    for (long long k = 0; k < 500; ++k) {
      for (int a = 0; a < 3; ++a) {
        (void)f.Update(static_cast<DeckChannel>(a), k, truth[k].p_NS_N[a]);
        (void)f.Update(static_cast<DeckChannel>(3 + a), k, truth[k].euler_rad[a]);
      }
      (void)f.Predict(k + 3, &d);
      (void)f.health(k);
    }
  });
  EXPECT_EQ(n, 0);
}

}  // namespace

namespace {

// PredictSeries is Predict at every tick of its series, by a rotation recurrence rather
// than a closed form at each: equal to rounding (1e-12 of the 4 deg, 0.3 m deck over 80
// steps of 3 ticks), with two modes a channel and yaw wrapped.
TEST(DeckEstimator, PredictSeriesIsPredictAtEachTick) {
  const tl::DeckMotionParams deck = MultisineDeck();
  DeckEstimatorParams p = OneMode(0.8);
  p.num_modes = 2;
  p.initial_freq_radps = {0.8, 2.0, 1.0};
  DeckEstimator f(p);
  const long long now = std::llround(20.0 / kTick);
  for (long long k = 0; k <= now; ++k) {
    const DeckState d = tl::DeckAt(deck, k * kTick);
    const double v[tl::kNumDeckChannels] = {d.p_NS_N[0],   d.p_NS_N[1],   d.p_NS_N[2],
                                            d.euler_rad[0], d.euler_rad[1], d.euler_rad[2]};
    for (int c = 0; c < tl::kNumDeckChannels; ++c) (void)f.Update(static_cast<DeckChannel>(c), k, v[c]);
  }
  constexpr int kCount = 80;
  constexpr long long kStep = 3;
  std::array<DeckState, kCount> series;
  ASSERT_TRUE(f.PredictSeries(now + 2, kStep, kCount, series.data()));
  double worst = 0.0;
  for (int m = 0; m < kCount; ++m) {
    DeckState one;
    ASSERT_TRUE(f.Predict(now + 2 + m * kStep, &one));
    const DeckState& s = series[static_cast<size_t>(m)];
    for (const auto& [a, b] : {std::pair{&s.p_NS_N, &one.p_NS_N}, {&s.v_NS_N, &one.v_NS_N}, {&s.a_NS_N, &one.a_NS_N},
                               {&s.euler_rad, &one.euler_rad}, {&s.euler_rate_radps, &one.euler_rate_radps},
                               {&s.euler_acc_radps2, &one.euler_acc_radps2}}) {
      worst = std::max(worst, (*a - *b).cwiseAbs().maxCoeff());
    }
    if (m == 0) {
      EXPECT_EQ(s.euler_rad, one.euler_rad);  // the first is Predict's own closed form
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_FALSE(DeckEstimator(p).PredictSeries(now, kStep, kCount, series.data()));  // nothing fused
}

}  // namespace
