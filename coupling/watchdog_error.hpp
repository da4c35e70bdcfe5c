#pragma once
// The error of a run that went numerically wrong: its message says where (step, time, cell or
// particle) and why. Runners stop on it with exit 3 and a diagnostic checkpoint (docs/reliability.md).
#include <stdexcept>

namespace coupling {

class WatchdogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace coupling
