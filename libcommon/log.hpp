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

// Prints "[tool] phase: 0.123 s" on stderr with -v when it goes out of scope.
class PhaseTimer {
 public:
  explicit PhaseTimer(std::string phase);
  ~PhaseTimer();
  double elapsed_s() const;
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  std::string phase_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace offsetmesh
