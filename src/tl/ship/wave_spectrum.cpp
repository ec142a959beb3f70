#include "tl/ship/wave_spectrum.h"

#include <cmath>
#include <mutex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "tl/common/bad_value.h"

namespace tl {

namespace {

// The spectrum's shape before normalisation: Pierson-Moskowitz in Hs and wp,
// (5/16) Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4), whose m0 is Hs^2/16 exactly, times JONSWAP's
// peak enhancement gamma^r, r = exp(-(w - wp)^2 / (2 sigma^2 wp^2)).
double Shape(const WaveSpectrumParams& p, double wp, double w) {
  if (!(w > 0.0)) return 0.0;
  const double x = wp / w, x4 = x * x * x * x;
  const double pm = 0.3125 * p.Hs_m * p.Hs_m * x4 / w * std::exp(-1.25 * x4);
  if (p.kind == SpectrumKind::kPiersonMoskowitz || p.gamma == 1.0) return pm;
  const double sigma = w <= wp ? p.sigma_below : p.sigma_above;
  const double d = (w - wp) / (sigma * wp);
  return pm * std::pow(p.gamma, std::exp(-0.5 * d * d));
}

// int_0^inf w^n f(w) dw by GSL's QAGIU, f = scale * Shape.
double Moment(const WaveSpectrumParams& p, double wp, double scale, int n) {
  struct Ctx {
    const WaveSpectrumParams* p;
    double wp, scale;
    int n;
  } ctx{&p, wp, scale, n};
  gsl_function f;
  f.function = [](double w, void* c) {
    const Ctx& k = *static_cast<const Ctx*>(c);
    return k.scale * std::pow(w, k.n) * Shape(*k.p, k.wp, w);
  };
  f.params = &ctx;
  constexpr size_t kLimit = 1000;
  // GSL's default handler aborts: its errors are statuses here (set once, for every thread).
  static std::once_flag handler_off;
  std::call_once(handler_off, [] { gsl_set_error_handler_off(); });
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(kLimit);
  if (ws == nullptr) throw std::invalid_argument("spectral moment: no memory for the integration");
  double result = 0.0, abserr = 0.0;
  const int status = gsl_integration_qagiu(&f, 0.0, 0.0, 1e-10, kLimit, ws, &result, &abserr);
  gsl_integration_workspace_free(ws);
  if (status != GSL_SUCCESS) throw std::invalid_argument(std::string("spectral moment: ") + gsl_strerror(status));
  return result;
}

}  // namespace

WaveSpectrum MakeWaveSpectrum(const WaveSpectrumParams& p) {
  if (!(std::isfinite(p.Hs_m) && p.Hs_m > 0.0)) ThrowBadValue("Hs_m", p.Hs_m, "must be finite and > 0");
  if (!(std::isfinite(p.Tp_s) && p.Tp_s > 0.0)) ThrowBadValue("Tp_s", p.Tp_s, "must be finite and > 0");
  if (!(std::isfinite(p.gamma) && p.gamma >= 1.0 && p.gamma <= 20.0)) {
    ThrowBadValue("gamma", p.gamma, "must be in [1, 20]");
  }
  if (!(std::isfinite(p.sigma_below) && p.sigma_below > 0.0)) ThrowBadValue("sigma_below", p.sigma_below, "must be > 0");
  if (!(std::isfinite(p.sigma_above) && p.sigma_above > 0.0)) ThrowBadValue("sigma_above", p.sigma_above, "must be > 0");
  WaveSpectrum s;
  s.params = p;
  s.wp_radps = 2.0 * std::numbers::pi / p.Tp_s;
  // Normalise: the shape's m0 against Hs^2/16.
  s.scale = p.Hs_m * p.Hs_m / 16.0 / Moment(p, s.wp_radps, 1.0, 0);
  return s;
}

double SpectralDensity(const WaveSpectrum& s, double w_radps) {
  return s.scale * Shape(s.params, s.wp_radps, w_radps);
}

double SpectralMoment(const WaveSpectrum& s, int n) {
  if (n < 0 || n > 4) throw std::invalid_argument("spectral moment: n must be in 0..4, got " + std::to_string(n));
  return Moment(s.params, s.wp_radps, s.scale, n);
}

SeaState BalesSeaState(int number) {
  // Bales (1983), North Atlantic: mean significant height and most probable modal period.
  switch (number) {
    case 2: return {0.3, 7.5};
    case 3: return {0.88, 7.5};
    case 4: return {1.88, 8.8};
    case 5: return {3.25, 9.7};
    case 6: return {5.0, 12.4};
    default: break;
  }
  throw std::invalid_argument("sea_state: " + std::to_string(number) + ": must be 2 to 6 (Bales' table)");
}

std::vector<WaveComponent> SynthesizeWaves(const WaveSpectrum& s, int n, std::uint64_t seed) {
  if (n < 1) throw std::invalid_argument("wave components: " + std::to_string(n) + ": must be >= 1");
  const double lo = 0.5 * s.wp_radps, hi = 5.0 * s.wp_radps, dw = (hi - lo) / n;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<WaveComponent> waves(static_cast<size_t>(n));
  // Each bin: a frequency drawn within it, then a phase; the amplitude of its S dw.
  for (int i = 0; i < n; ++i) {
    WaveComponent& c = waves[static_cast<size_t>(i)];
    c.w_radps = lo + (i + unit(rng)) * dw;
    c.phase_rad = 2.0 * std::numbers::pi * unit(rng);
    c.amp_m = std::sqrt(2.0 * SpectralDensity(s, c.w_radps) * dw);
  }
  return waves;
}

double WaveElevation(const std::vector<WaveComponent>& waves, double t_s) {
  double z = 0.0;
  for (const WaveComponent& c : waves) z += c.amp_m * std::cos(c.w_radps * t_s + c.phase_rad);
  return z;
}

}  // namespace tl
