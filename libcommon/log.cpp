#include "libcommon/log.hpp"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <iostream>

namespace offsetmesh {
namespace {
std::string g_tool = "offsetmesh";
Verbosity g_verbosity = Verbosity::normal;
}  // namespace

void set_log_tool(const std::string& tool_name) { g_tool = tool_name; }
void set_verbosity(Verbosity v) { g_verbosity = v; }
Verbosity verbosity() { return g_verbosity; }
bool progress_enabled() { return g_verbosity != Verbosity::quiet && isatty(STDERR_FILENO); }

void log_info(const std::string& message) {
  if (g_verbosity >= Verbosity::normal) std::cerr << "[" << g_tool << "] " << message << "\n";
}
void log_verbose(const std::string& message) {
  if (g_verbosity >= Verbosity::verbose) std::cerr << "[" << g_tool << "] " << message << "\n";
}
// Warnings are printed under -q too: a quiet run (the drivers') must still say what it ignored or
// could not honour.
void log_warning(const std::string& message) {
  std::cerr << "[" << g_tool << "] warning: " << message << "\n";  // even under -q
}
void log_progress(const std::string& message) {
  if (progress_enabled()) std::cerr << "\r[" << g_tool << "] " << message << "\033[K" << std::flush;
}

void log_progress_end() {
  if (progress_enabled()) std::cerr << "\n" << std::flush;
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Stopwatch::Stopwatch() : start_(std::chrono::steady_clock::now()), cpu_start_(process_cpu_seconds()) {}
void Stopwatch::restart() {
  start_ = std::chrono::steady_clock::now();
  cpu_start_ = process_cpu_seconds();
}
double Stopwatch::wall_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
double Stopwatch::cpu_s() const { return process_cpu_seconds() - cpu_start_; }

PhaseTimer::PhaseTimer(std::string phase, Report report) : phase_(std::move(phase)), report_(report) {}
PhaseTimer::~PhaseTimer() {
  if (g_verbosity < Verbosity::verbose) return;
  char buf[96];
  if (report_ == Report::wall_and_cpu) std::snprintf(buf, sizeof buf, "%.3f s (CPU %.3f s)", watch_.wall_s(), watch_.cpu_s());
  else std::snprintf(buf, sizeof buf, "%.3f s", watch_.wall_s());
  std::cerr << "[" << g_tool << "] " << phase_ << ": " << buf << "\n";
}
double PhaseTimer::elapsed_s() const { return watch_.wall_s(); }

}  // namespace offsetmesh
