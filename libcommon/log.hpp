// Tagged stderr logging and stopwatch scopes. stdout is reserved for data (a tool writing to "-").
#pragma once

#include <chrono>
#include <string>

namespace offsetmesh {

enum class Verbosity { quiet = 0, normal = 1, verbose = 2 };

// Process-wide settings, set once by run_tool() from -q / -v.
void set_log_tool(const std::string& tool_name);
void set_verbosity(Verbosity v);
Verbosity verbosity();
bool progress_enabled();  // normal verbosity and stderr is a terminal

void log_info(const std::string& message);     // shown unless -q
void log_verbose(const std::string& message);  // shown with -v
// "[tool] warning: message" on stderr, always: -q silences information, never a warning.
void log_warning(const std::string& message);
void log_progress(const std::string& message); // overwritten line, only on a terminal
void log_progress_end();                       // ends a progress line (newline), only on a terminal

// Seconds of the process's CPU time (all threads), CLOCK_PROCESS_CPUTIME_ID.
double process_cpu_seconds();

// Wall-clock and process CPU seconds since construction or restart(). On a shared machine the
// wall time of a phase says little; its CPU time is what the phase costs.
class Stopwatch {
 public:
  Stopwatch();
  void restart();
  double wall_s() const;
  double cpu_s() const;

 private:
  std::chrono::steady_clock::time_point start_;
  double cpu_start_;
};

// Prints "[tool] phase: 0.123 s" on stderr with -v when it goes out of scope; with
// Report::wall_and_cpu "[tool] phase: 0.123 s (CPU 0.098 s)" (fem2d's phases).
class PhaseTimer {
 public:
  enum class Report { wall, wall_and_cpu };
  explicit PhaseTimer(std::string phase, Report report = Report::wall);
  ~PhaseTimer();
  double elapsed_s() const;
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  std::string phase_;
  Report report_;
  Stopwatch watch_;
};

}  // namespace offsetmesh
