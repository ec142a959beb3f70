// The sea's spectra (issue 12, part 1): Pierson-Moskowitz and JONSWAP normalised to Hs,
// their peak at wp, Bales' table, and a synthesised record's Hs and Welch spectrum peak.
#include <cmath>
#include <cstdio>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tl/ship/wave_spectrum.h"

namespace {

tl::WaveSpectrumParams Params(tl::SpectrumKind kind, double Hs, double Tp, double gamma = 3.3) {
  tl::WaveSpectrumParams p;
  p.kind = kind;
  p.Hs_m = Hs;
  p.Tp_s = Tp;
  p.gamma = gamma;
  return p;
}

TEST(WaveSpectrum, NormalisedSoThatFourRootM0IsHs) {
  // PM's closed form has m0 = Hs^2/16 already (scale 1 to the integration's 1e-10);
  // JONSWAP's peak needs a scale, which DNV's fit 1 - 0.287 ln(gamma) approximates (to
  // about 1% at gamma = 3.3).
  const tl::WaveSpectrum pm = tl::MakeWaveSpectrum(Params(tl::SpectrumKind::kPiersonMoskowitz, 1.88, 8.8));
  EXPECT_NEAR(pm.scale, 1.0, 1e-9);
  for (double gamma : {1.0, 2.0, 3.3, 7.0}) {
    const tl::WaveSpectrum j = tl::MakeWaveSpectrum(Params(tl::SpectrumKind::kJonswap, 3.25, 9.7, gamma));
    EXPECT_NEAR(4.0 * std::sqrt(tl::SpectralMoment(j, 0)), 3.25, 3.25 * 1e-9) << gamma;
    if (gamma == 3.3) {
      EXPECT_NEAR(j.scale, 1.0 - 0.287 * std::log(gamma), 0.01);
    }
  }
  // PM's moments in closed form: with S = A w^-5 exp(-B w^-4), B = 5/4 wp^4,
  // m_n = A/4 B^((n-4)/4) Gamma((4-n)/4); so its mean period T1 = 2 pi m0/m1 is
  // Tp / (Gamma(3/4) (5/4)^(1/4)) = 0.7718 Tp.
  const double T1 = 2.0 * std::numbers::pi * tl::SpectralMoment(pm, 0) / tl::SpectralMoment(pm, 1);
  EXPECT_NEAR(T1 / 8.8, 1.0 / (std::tgamma(0.75) * std::pow(1.25, 0.25)), 1e-8);
}

TEST(WaveSpectrum, PeaksAtTheModalFrequency) {
  for (tl::SpectrumKind kind : {tl::SpectrumKind::kPiersonMoskowitz, tl::SpectrumKind::kJonswap}) {
    const tl::WaveSpectrum s = tl::MakeWaveSpectrum(Params(kind, 0.88, 7.5));
    const double wp = s.wp_radps, S = tl::SpectralDensity(s, wp);
    EXPECT_GT(S, tl::SpectralDensity(s, wp * (1.0 - 1e-3)));
    EXPECT_GT(S, tl::SpectralDensity(s, wp * (1.0 + 1e-3)));
  }
  EXPECT_EQ(tl::SpectralDensity(tl::MakeWaveSpectrum({}), 0.0), 0.0);
}

TEST(WaveSpectrum, BalesTableAndBadParameters) {
  EXPECT_DOUBLE_EQ(tl::BalesSeaState(3).Hs_m, 0.88);
  EXPECT_DOUBLE_EQ(tl::BalesSeaState(4).Tp_s, 8.8);
  EXPECT_DOUBLE_EQ(tl::BalesSeaState(5).Hs_m, 3.25);
  EXPECT_THROW(tl::BalesSeaState(7), std::invalid_argument);
  const auto message = [](tl::WaveSpectrumParams p) -> std::string {
    try {
      tl::MakeWaveSpectrum(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  tl::WaveSpectrumParams p;
  p.Hs_m = 0.0;
  EXPECT_EQ(message(p).rfind("Hs_m:", 0), 0u) << message(p);
  p = {};
  p.gamma = 0.5;
  EXPECT_EQ(message(p).rfind("gamma:", 0), 0u) << message(p);
  p = {};
  p.Tp_s = std::nan("");
  EXPECT_EQ(message(p).rfind("Tp_s:", 0), 0u) << message(p);
  EXPECT_THROW(tl::SynthesizeWaves(tl::MakeWaveSpectrum({}), 0, 1), std::invalid_argument);
}

// Welch's estimate of the one-sided PSD (m^2 s/rad) of x (sampled at dt) at w: Hann
// segments of n samples, half overlapping, each a direct DFT at w.
double WelchAt(const std::vector<double>& x, double dt, int n, double w) {
  std::vector<double> hann(static_cast<size_t>(n));
  double u = 0.0;
  for (int k = 0; k < n; ++k) {
    hann[static_cast<size_t>(k)] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * k / n);
    u += hann[static_cast<size_t>(k)] * hann[static_cast<size_t>(k)];
  }
  double sum = 0.0;
  int segments = 0;
  for (size_t start = 0; start + static_cast<size_t>(n) <= x.size(); start += static_cast<size_t>(n / 2)) {
    std::complex<double> X = 0.0;
    for (int k = 0; k < n; ++k) X += hann[static_cast<size_t>(k)] * x[start + k] * std::polar(1.0, -w * k * dt);
    sum += std::norm(X);
    ++segments;
  }
  // Two-sided |X|^2 dt / U over 2 pi, doubled for one side.
  return 2.0 * sum / segments * dt / u / (2.0 * std::numbers::pi);
}

TEST(WaveSpectrum, ASynthesisedRecordHasItsHsAndPeak) {
  // Sea state 4 on JONSWAP, 200 components, 20 h at 1 Hz: Hs within 5% of the target,
  // the Welch spectrum's peak within 5% of wp and its level around the peak within 10%.
  // Another seed gives another record, the same seed the same.
  const tl::SeaState ss = tl::BalesSeaState(4);
  const tl::WaveSpectrum s = tl::MakeWaveSpectrum(Params(tl::SpectrumKind::kJonswap, ss.Hs_m, ss.Tp_s));
  const std::vector<tl::WaveComponent> waves = tl::SynthesizeWaves(s, 200, 42);
  const double dt = 1.0;
  std::vector<double> z(72000);
  double sq = 0.0;
  for (size_t i = 0; i < z.size(); ++i) {
    z[i] = tl::WaveElevation(waves, static_cast<double>(i) * dt);
    sq += z[i] * z[i];
  }
  const double Hs = 4.0 * std::sqrt(sq / static_cast<double>(z.size()));
  EXPECT_NEAR(Hs, ss.Hs_m, 0.05 * ss.Hs_m);

  // The Welch estimate on a grid of 0.25% of wp: its peak, and its mean over 0.8 ... 1.2 wp
  // against the spectrum's there (the estimate's ripple between components, 0.016 rad/s
  // apart against its 0.018 rad/s resolution, averages out over the band).
  const int n = 512;
  double best_w = 0.0, best = 0.0, band_est = 0.0, band_true = 0.0;
  for (double w = 0.5 * s.wp_radps; w <= 1.5 * s.wp_radps; w += 0.0025 * s.wp_radps) {
    const double S = WelchAt(z, dt, n, w);
    if (S > best) {
      best = S;
      best_w = w;
    }
    if (std::abs(w / s.wp_radps - 1.0) <= 0.2) {
      band_est += S;
      band_true += tl::SpectralDensity(s, w);
    }
  }
  std::printf("Hs %.4f m (target %.2f), Welch peak at %.4f wp, band level %.4f of the spectrum's\n", Hs, ss.Hs_m,
              best_w / s.wp_radps, band_est / band_true);
  EXPECT_NEAR(best_w, s.wp_radps, 0.05 * s.wp_radps);
  EXPECT_NEAR(band_est / band_true, 1.0, 0.1);

  const std::vector<tl::WaveComponent> again = tl::SynthesizeWaves(s, 200, 42);
  const std::vector<tl::WaveComponent> other = tl::SynthesizeWaves(s, 200, 43);
  EXPECT_EQ(tl::WaveElevation(again, 123.4), tl::WaveElevation(waves, 123.4));
  EXPECT_NE(tl::WaveElevation(other, 123.4), tl::WaveElevation(waves, 123.4));
}

}  // namespace
