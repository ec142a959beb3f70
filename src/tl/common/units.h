// Unit conversions, each defined once: angles (deg <-> rad) and frequencies (Hz <-> rad/s).
// Keys and outputs whose suffix names a unit (_deg, _hz) convert through these; internally
// everything is SI and radians. Each helper is one multiplication or division by the
// constant beside it, so x * kRadPerDeg and DegToRad(x) give the same double.
#pragma once

#include <numbers>

namespace tl {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;  // rad in one degree
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;  // degrees in one radian
inline constexpr double kRadpsPerHz = 2.0 * std::numbers::pi;   // rad/s in one Hz

constexpr double DegToRad(double deg) { return deg * kRadPerDeg; }
constexpr double RadToDeg(double rad) { return rad * kDegPerRad; }
constexpr double HzToRadps(double hz) { return kRadpsPerHz * hz; }
constexpr double RadpsToHz(double radps) { return radps / kRadpsPerHz; }

}  // namespace tl
