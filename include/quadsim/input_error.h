// quadsim's one exception for bad input: a file, key or value that cannot be
// used. Its message is one line naming the file, the key, the bad value and
// what was expected, exactly as the `quadsim` command prints it (exit 2).
#pragma once

#include <stdexcept>

namespace quadsim {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace quadsim
