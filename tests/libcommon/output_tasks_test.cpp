// libcommon/output_tasks.hpp: the one runner of post_process's and assess's output files. Every
// task's file appears only when all have been written; a failing task leaves none of the set (an
// earlier run's files of the set removed too) and its error, the first in the tasks' order, is the
// one reported, whatever the number of threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/output_tasks.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

using test::folder_entries;

std::string text_or_empty(const std::string& path) { return fs::exists(path) ? read_file_text(path) : std::string(); }

// Tasks writing a.txt ... (count files); task FAIL (if any) throws "task K failed" instead. Every
// task checks that no file of the set is in place before all are written.
std::vector<OutputTask> tasks_in(const std::string& d, int count, std::vector<int> fail = {}) {
  std::vector<OutputTask> tasks;
  for (int k = 0; k < count; ++k) {
    const std::string path = d + "/" + std::string(1, char('a' + k)) + ".txt";
    const bool fails = std::find(fail.begin(), fail.end(), k) != fail.end();
    tasks.push_back({"write " + path, {path}, [path, fails, k, d, count] {
                       for (int j = 0; j < count; ++j)
                         if (text_or_empty(d + "/" + std::string(1, char('a' + j)) + ".txt") == "new")
                           throw std::runtime_error("a file of the set was in place before the set was written");
                       if (fails) throw InputError("task " + std::to_string(k) + " failed");
                       write_file_atomic(path, "new");
                     }});
  }
  return tasks;
}

}  // namespace

TEST(OutputTasks, EveryFileOfTheSetIsWrittenOnAnyNumberOfThreads) {
  for (std::size_t threads : {1, 2, 8}) {
    const std::string d = test::scratch_dir("OutputTasks.All." + std::to_string(threads));
    write_file_atomic(d + "/b.txt", "old");
    std::vector<OutputTask> tasks = tasks_in(d, 5);
    run_output_tasks(tasks, threads);
    EXPECT_EQ(folder_entries(d), (std::vector<std::string>{"a.txt", "b.txt", "c.txt", "d.txt", "e.txt"})) << threads << " threads";
    for (const auto& n : folder_entries(d)) EXPECT_EQ(read_file_text(d + "/" + n), "new") << n;
    for (const auto& t : tasks) EXPECT_GE(t.seconds, 0.0) << t.name;
  }
}

TEST(OutputTasks, AFailureLeavesNoneOfTheSetAndReportsTheFirstFailingTask) {
  for (std::size_t threads : {1, 3}) {
    const std::string d = test::scratch_dir("OutputTasks.Failure." + std::to_string(threads));
    for (const char* f : {"/a.txt", "/d.txt", "/mine.txt"}) write_file_atomic(d + f, "old");
    std::vector<OutputTask> tasks = tasks_in(d, 4, {1, 3});
    try {
      run_output_tasks(tasks, threads);
      FAIL() << "a failing task must fail the set";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "task 1 failed") << threads << " threads";
    }
    // The earlier run's a.txt and d.txt would look current beside a failure: removed. A file that
    // is no task's stays.
    EXPECT_EQ(folder_entries(d), (std::vector<std::string>{"mine.txt"})) << threads << " threads";
  }
}

TEST(OutputTasks, NoTasksIsAnEmptySet) {
  std::vector<OutputTask> none;
  EXPECT_NO_THROW(run_output_tasks(none, 4));
  EXPECT_GE(output_threads(3), std::size_t{1});
  EXPECT_LE(output_threads(3), std::size_t{3});
  EXPECT_EQ(output_threads(0), std::size_t{1});
}
