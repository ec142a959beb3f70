// Open-loop input logs: CSV with header t,a,b,dcol,dped,F and rows in increasing t.
#pragma once

#include <string>
#include <vector>

#include "tl/common/types.h"

namespace tl {

struct InputSample {
  double t_s = 0.0;
  Inputs u;
};

// Reads and validates the file; throws ConfigError naming the file and line.
std::vector<InputSample> LoadInputsCsv(const std::string& path);

// Zero-order hold: the last sample with t_s <= t (the first sample before it starts).
// `cursor` remembers the position between calls of a forward-running simulation.
const Inputs& HoldInput(const std::vector<InputSample>& samples, double t_s, size_t* cursor);

}  // namespace tl
