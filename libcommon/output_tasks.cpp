#include "libcommon/output_tasks.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <thread>

#include "libcommon/log.hpp"
#include "libcommon/output_set.hpp"

namespace offsetmesh {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", s);
  return buf;
}

}  // namespace

std::size_t output_threads(std::size_t most) {
  const unsigned hw = std::thread::hardware_concurrency();
  return std::clamp<std::size_t>(hw == 0 ? 1 : hw, 1, std::max<std::size_t>(most, 1));
}

double run_output_tasks(std::vector<OutputTask>& tasks, std::size_t threads) {
  std::vector<std::string> members;
  for (const OutputTask& t : tasks) members.insert(members.end(), t.files.begin(), t.files.end());
  OutputSet output_set(std::move(members));

  const auto wall = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(tasks.size());
  auto worker = [&] {
    for (std::size_t k; (k = next++) < tasks.size();) {
      const auto start = std::chrono::steady_clock::now();
      try {
        tasks[k].run();
      } catch (...) {
        errors[k] = std::current_exception();
      }
      tasks[k].seconds = seconds_since(start);
    }
  };
  const std::size_t n = std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(tasks.size(), 1));
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) {
      output_set.abort();
      std::rethrow_exception(e);
    }
  output_set.commit();
  const double total = seconds_since(wall);
  for (const auto& t : tasks) log_verbose(t.name + ": " + seconds_text(t.seconds));
  log_verbose("outputs on " + std::to_string(n) + " thread(s): " + seconds_text(total));
  return total;
}

}  // namespace offsetmesh
