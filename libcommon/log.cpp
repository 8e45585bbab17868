#include "libcommon/log.hpp"

#include <unistd.h>

#include <cstdio>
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

PhaseTimer::PhaseTimer(std::string phase) : phase_(std::move(phase)), start_(std::chrono::steady_clock::now()) {}
PhaseTimer::~PhaseTimer() {
  if (g_verbosity >= Verbosity::verbose) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f s", elapsed_s());
    std::cerr << "[" << g_tool << "] " << phase_ << ": " << buf << "\n";
  }
}
double PhaseTimer::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace offsetmesh
