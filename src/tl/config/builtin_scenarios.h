// The built-in scenarios: scenarios/<name>.yaml compiled into the program.
#pragma once

#include <string>
#include <vector>

namespace tl {

struct BuiltinScenario {
  std::string name;
  std::string yaml;
};
const std::vector<BuiltinScenario>& BuiltinScenarios();

}  // namespace tl
