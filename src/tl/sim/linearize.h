// Linearisation of the closed loop about hover: the map of the state over one HLC period
// (controller updates, zero-order hold, RK4, all as Simulate runs them) on a level,
// static deck, with the helicopter h_d above the anchor at rest: the paper case's mean
// condition. Its Jacobian by central differences; eigenvalues as s = ln(lambda) / T.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "tl/config/scenario.h"

namespace tl {

struct ClosedLoopMode {
  std::complex<double> s;   // continuous-time eigenvalue (1/s)
  std::string dominant;     // the three states with the largest share of the eigenvector
};

struct Linearization {
  double period_s = 0.0;
  StateVec x_eq = StateVec::Zero();
  double drift = 0.0;       // |Phi(x_eq) - x_eq|: how closely x_eq is a fixed point
  Eigen::Matrix<double, 13, 13> A;  // discrete-time Jacobian of Phi at x_eq
  std::vector<ClosedLoopMode> modes;  // sorted by real part, largest first
};

// Throws ConfigError for an open-loop scenario or an HLC period that is not a whole
// number of LLC periods; std::runtime_error if a perturbed run stops.
Linearization LinearizeClosedLoop(Scenario s);

// The 13 state names, in StateVec order.
const std::vector<std::string>& StateNames();

}  // namespace tl
