// Truth adapter: what a perfect sensor suite would hand the autopilot, computed from the
// plant's state and cable geometry. The simulator uses it until sensing replaces it; tests
// and benchmarks use it to build exact inputs for the controller.
#pragma once

#include "tl/control/controller_types.h"
#include "tl/plant/plant.h"

namespace tl {

// The helicopter estimate equal to the true state x (R_NH its rotation).
HelicopterEstimate TrueEstimate(const StateVec& x, const Mat3& R_NH);

// The helicopter-end cable measurement (elevation, azimuth, length) of the true geometry.
CableMeasurement TrueCable(const CableGeometry& c);

}  // namespace tl
