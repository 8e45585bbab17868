// The output files of one tool run, written at once and published together. post_process (the
// grid and its exports) and assess (density.json and its pictures) write independent files from
// one finished result: each file is a task, the tasks run on a few threads (the second core formats
// numbers or draws while the first writes), and the whole set goes through one OutputSet
// (libcommon/output_set.hpp): renamed into place only when every task has written its files, none
// of them left behind when one fails.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace offsetmesh {

struct OutputTask {
  std::string name;                // for the log, e.g. "write mesh.msh"
  std::vector<std::string> files;  // every path the task writes (the members of the output set)
  std::function<void()> run;       // writes them with write_file_atomic (or anything that defers to the set)
  double seconds = 0;              // filled in by run_output_tasks
};

// Threads for output tasks on this machine: the hardware's, clamped to [1, most].
std::size_t output_threads(std::size_t most);

// Runs TASKS (roughly the longest first, so that the last to start are short) on up to THREADS
// threads, the calling thread included, inside one OutputSet of every task's files. When all have
// succeeded the set is committed; otherwise it is aborted (the temporaries and an earlier run's
// files of the set removed) and the error of the first failing task in TASKS' order is rethrown,
// whatever the order the threads met them in. Each task's seconds are logged (verbose) after all
// have ended, in TASKS' order. Returns the wall seconds of the whole set.
double run_output_tasks(std::vector<OutputTask>& tasks, std::size_t threads);

}  // namespace offsetmesh
