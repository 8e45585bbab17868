// stress_runner: meshes the random stress domains of a seed range and checks every mesh.
//
// Purpose:  the body of scripts/stress: for seeds FIRST .. FIRST+COUNT-1, generate the domain
//           (tests/stress/stress_domains.hpp), run data_input, pre_process, mesh2d per region and
//           post_process, check the grid (tests/stress/stress_check.hpp).
// Reads:    nothing but the tools in BIN.
// Writes:   WORK/seed-S/ per domain (removed when valid unless --keep), one JSON line per domain on
//           stdout: {"seed", "ok", "stage", "message", "nodes", "triangles", "regions", "seconds"}.
// Sample runs:
//   stress_runner --bin build/bin --work /tmp/stress --first 0 --count 100
//   stress_runner --bin build/bin --work /tmp/stress --first 17 --count 1 --keep --print-problem
#include <filesystem>
#include <iostream>
#include <string>

#include "libcommon/json_file.hpp"
#include "tests/stress/stress_check.hpp"

int main(int argc, char** argv) {
  std::string bin, work = "/tmp/offsetmesh-stress";
  std::uint64_t first = 0, count = 1;
  bool keep = false, print_problem = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "stress_runner: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--bin") bin = value();
    else if (a == "--work") work = value();
    else if (a == "--first") first = std::stoull(value());
    else if (a == "--count") count = std::stoull(value());
    else if (a == "--keep") keep = true;
    else if (a == "--print-problem") print_problem = true;
    else {
      std::cerr << "stress_runner: unknown argument " << a << "\n";
      return 2;
    }
  }
  if (bin.empty()) {
    std::cerr << "stress_runner: --bin BIN is required\n";
    return 2;
  }
  int failures = 0;
  for (std::uint64_t s = first; s < first + count; ++s) {
    const auto domain = offsetmesh::stress::make_domain(s);
    if (print_problem) std::cerr << domain.problem_json();
    const std::string dir = work + "/seed-" + std::to_string(s);
    const auto r = offsetmesh::stress::run_case(domain, dir, bin);
    offsetmesh::Json line = {{"seed", s},           {"ok", r.ok},       {"stage", r.failed_stage},
                             {"message", r.message}, {"nodes", r.nodes}, {"triangles", r.triangles},
                             {"regions", r.regions}, {"min_angle_deg", r.min_angle_deg},
                             {"kind", domain.kind},  {"resolution", domain.boundary_resolution},
                             {"holes", domain.holes.size() + domain.inclusion_holes.size()},
                             {"inclusions", domain.inclusions.size()}, {"seconds", r.seconds}};
    std::cout << line.dump() << std::endl;
    if (!r.ok) ++failures;
    if (r.ok && !keep) std::filesystem::remove_all(dir);
  }
  return failures == 0 ? 0 : 1;
}
