#pragma once
// Errors the command line reports as bad input (exit code 2), as opposed to bugs.
#include <stdexcept>
#include <string>

namespace advroad {

// A value, file or key supplied by the user is wrong. The message names it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace advroad
