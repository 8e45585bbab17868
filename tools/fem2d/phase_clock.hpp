// fem2d's phase timer for -v: wall and process CPU seconds (all threads) of one phase, as
// "[fem2d] assemble: 0.512 s (CPU 0.498 s)". On a shared machine the wall time of a phase says
// little; its CPU time is what the phase costs.
#pragma once

#include <chrono>
#include <string>

namespace offsetmesh::fem2d {

double process_cpu_seconds();  // CLOCK_PROCESS_CPUTIME_ID

class PhaseClock {
 public:
  explicit PhaseClock(std::string phase);
  ~PhaseClock();
  PhaseClock(const PhaseClock&) = delete;
  PhaseClock& operator=(const PhaseClock&) = delete;

 private:
  std::string phase_;
  std::chrono::steady_clock::time_point start_;
  double cpu_start_;
};

}  // namespace offsetmesh::fem2d
