// The one exception type for bad user input (quadsim::InputError, part of the
// public API: include/quadsim/input_error.h) and the house format of its
// one-line message.
#pragma once

#include <string>

#include "quadsim/input_error.h"

namespace quadsim {

// "<file>: <where>: <problem>" — the house format for input errors.
inline InputError input_error(const std::string& file, const std::string& where, const std::string& problem) {
  return InputError(file + ": " + where + ": " + problem);
}

}  // namespace quadsim
