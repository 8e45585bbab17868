// libcommon/log.hpp: a Stopwatch counts wall and process CPU seconds from its start (or restart);
// a PhaseTimer prints its phase's line on stderr under -v only, with the CPU figure when asked.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "libcommon/log.hpp"

using namespace offsetmesh;

namespace {

// Burns a little CPU so that both clocks move.
double busy_work() {
  volatile double s = 0;
  for (int i = 0; i < 200000; ++i) s = s + 1e-9 * i;
  return s;
}

std::string timer_output(Verbosity v, const std::string& phase, PhaseTimer::Report report) {
  set_log_tool("log_test");
  set_verbosity(v);
  testing::internal::CaptureStderr();
  {
    PhaseTimer timer(phase, report);
    busy_work();
  }
  std::string text = testing::internal::GetCapturedStderr();
  set_verbosity(Verbosity::normal);
  return text;
}

}  // namespace

TEST(Stopwatch, CountsWallAndCpuFromItsStartOrRestart) {
  Stopwatch watch;
  busy_work();
  const double wall = watch.wall_s(), cpu = watch.cpu_s();
  EXPECT_GE(wall, 0.0);
  EXPECT_GE(cpu, 0.0);
  EXPECT_GE(watch.wall_s(), wall);  // monotonic
  watch.restart();
  EXPECT_GE(watch.wall_s(), 0.0);
  EXPECT_GE(watch.cpu_s(), 0.0);
  EXPECT_GT(process_cpu_seconds(), 0.0);  // this process has run
}

TEST(PhaseTimer, PrintsThePhaseUnderVerboseOnly) {
  EXPECT_EQ(timer_output(Verbosity::normal, "read", PhaseTimer::Report::wall), "");
  EXPECT_EQ(timer_output(Verbosity::quiet, "read", PhaseTimer::Report::wall_and_cpu), "");
  const std::string wall = timer_output(Verbosity::verbose, "read", PhaseTimer::Report::wall);
  EXPECT_TRUE(std::regex_match(wall, std::regex(R"(\[log_test\] read: \d+\.\d{3} s\n)"))) << wall;
}

TEST(PhaseTimer, AddsTheProcessCpuTimeWhenAsked) {
  const std::string both = timer_output(Verbosity::verbose, "  assemble", PhaseTimer::Report::wall_and_cpu);
  EXPECT_TRUE(std::regex_match(both, std::regex(R"(\[log_test\]   assemble: \d+\.\d{3} s \(CPU \d+\.\d{3} s\)\n)"))) << both;
}
