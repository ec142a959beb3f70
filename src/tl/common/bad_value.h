// The one-line message of a validator that refuses a number: "key: value: why".
#pragma once

#include <stdexcept>
#include <string>

namespace tl {

// Throws std::invalid_argument("key: value: why") (the value as std::to_string writes it).
[[noreturn]] inline void ThrowBadValue(const char* key, double value, const char* why) {
  throw std::invalid_argument(std::string(key) + ": " + std::to_string(value) + ": " + why);
}

}  // namespace tl
