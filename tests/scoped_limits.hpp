// The input limits of this process (the memory limit, the largest horizon)
// set for the life of one object (the planner tests that run under a small
// memory limit).
#pragma once

#include "catlas/limits.hpp"

namespace catlas_test {

class ScopedMemoryLimit {
 public:
  /// `bytes` as the memory limit (0: the default), and `max_horizon` as the
  /// largest horizon when positive.
  explicit ScopedMemoryLimit(double bytes, int max_horizon = 0)
      : old_(catlas::input_limits()) {
    catlas::InputLimits l = old_;
    l.max_memory_bytes = bytes;
    if (max_horizon > 0) l.max_horizon = max_horizon;
    catlas::set_input_limits(l);
  }
  ~ScopedMemoryLimit() { catlas::set_input_limits(old_); }
  ScopedMemoryLimit(const ScopedMemoryLimit&) = delete;
  ScopedMemoryLimit& operator=(const ScopedMemoryLimit&) = delete;

 private:
  catlas::InputLimits old_;
};

}  // namespace catlas_test
