#include "tools/fem2d/phase_clock.hpp"

#include <cstdio>
#include <ctime>

#include "libcommon/log.hpp"

namespace offsetmesh::fem2d {

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

PhaseClock::PhaseClock(std::string phase)
    : phase_(std::move(phase)), start_(std::chrono::steady_clock::now()), cpu_start_(process_cpu_seconds()) {}

PhaseClock::~PhaseClock() {
  if (verbosity() < Verbosity::verbose) return;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char buf[96];
  std::snprintf(buf, sizeof buf, ": %.3f s (CPU %.3f s)", wall, process_cpu_seconds() - cpu_start_);
  log_verbose(phase_ + buf);
}

}  // namespace offsetmesh::fem2d
