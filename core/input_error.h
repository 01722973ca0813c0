// The one exception type for bad user input: files, keys, values.
//
// Its message is a single line that names the file, the key or element, the
// bad value and what was expected. The app prints it and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace quadsim {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<file>: <where>: <problem>" — the house format for input errors.
inline InputError input_error(const std::string& file, const std::string& where, const std::string& problem) {
  return InputError(file + ": " + where + ": " + problem);
}

}  // namespace quadsim
