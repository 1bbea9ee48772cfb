#pragma once
#include <stdexcept>
#include <string>

namespace dkf {

/// Something the user gave us is wrong (a file, a line in it, an option, a configuration key).
/// The message names where and what; the CLI prints it and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The computation cannot go on (a NaN, a covariance that is no longer positive definite). The
/// message names the epoch. The CLI prints it and exits with status 3.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dkf
