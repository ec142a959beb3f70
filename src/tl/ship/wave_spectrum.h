// Sea spectra (issue 12, part 1; docs/sea.md): the one-sided wave-elevation spectral
// density S(w) of a sea state (Pierson-Moskowitz or JONSWAP from Hs, Tp and gamma), its
// moments, Bales' sea-state table, and a record of it as a sum of wave components with
// phases drawn from a seed. Pure functions over validated parameters; the makers throw
// std::invalid_argument naming the bad parameter, nothing else throws.
#pragma once

#include <cstdint>
#include <vector>

namespace tl {

enum class SpectrumKind { kPiersonMoskowitz, kJonswap };

// A spectrum's parameters, as a scenario gives them.
struct WaveSpectrumParams {
  SpectrumKind kind = SpectrumKind::kJonswap;
  double Hs_m = 1.88;          // significant wave height, 4 sqrt(m0) (m)
  double Tp_s = 8.8;           // peak period (s): wp = 2 pi / Tp
  double gamma = 3.3;          // JONSWAP peak enhancement (>= 1; 1 is PM's shape)
  double sigma_below = 0.07;   // JONSWAP peak width for w <= wp
  double sigma_above = 0.09;   // JONSWAP peak width for w > wp
};

// Validated parameters with the peak frequency and the factor that makes 4 sqrt(m0) = Hs.
struct WaveSpectrum {
  WaveSpectrumParams params;
  double wp_radps = 0.0;  // 2 pi / Tp (rad/s)
  double scale = 1.0;     // multiplies the shape (PM's, times gamma^r) so that m0 = Hs^2/16
};

// Validates p ("Hs_m: ... must be > 0", Tp_s, gamma >= 1, sigmas > 0) and normalises the
// spectrum by integrating it over (0, inf) (GSL's QAGIU).
WaveSpectrum MakeWaveSpectrum(const WaveSpectrumParams& p);

// S(w) (m^2 s/rad) at w (rad/s); 0 for w <= 0.
double SpectralDensity(const WaveSpectrum& s, double w_radps);

// The n-th spectral moment m_n = int_0^inf w^n S(w) dw (m^2 (rad/s)^n), n in 0..4 (GSL's
// QAGIU to a relative 1e-10). m0 = Hs^2 / 16; the mean period is 2 pi m0 / m1.
double SpectralMoment(const WaveSpectrum& s, int n);

// A sea state's most probable significant height and modal period in the open North
// Atlantic (Bales 1983, "Designing ships to the natural environment"): numbers 2 to 6.
struct SeaState {
  double Hs_m = 0.0;
  double Tp_s = 0.0;
};
SeaState BalesSeaState(int number);  // throws std::invalid_argument outside 2..6

// One wave component a cos(w t + phase) of the elevation (m, rad/s, rad).
struct WaveComponent {
  double amp_m = 0.0;
  double w_radps = 0.0;
  double phase_rad = 0.0;
};

// n >= 1 components over [0.5 wp, 5 wp] (99.8% of PM's m0): n equal bins, the frequency
// of each drawn uniformly within its bin and its phase uniformly in [0, 2 pi), both from
// seed, and its amplitude sqrt(2 S(w) dw), so that the record's variance is the bins'
// sum of S dw and its frequencies have no common period. Throws for n < 1.
std::vector<WaveComponent> SynthesizeWaves(const WaveSpectrum& s, int n, std::uint64_t seed);

// The elevation sum_i a_i cos(w_i t + phase_i) (m) at t_s.
double WaveElevation(const std::vector<WaveComponent>& waves, double t_s);

}  // namespace tl
