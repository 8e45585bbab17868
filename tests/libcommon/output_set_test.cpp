// libcommon/output_set.hpp: write_file_atomic inside an OutputSet defers its renames to commit();
// a failure (or a set left without commit) removes the temporaries and every member's earlier file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/output_set.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

using test::folder_entries;

}  // namespace

TEST(OutputSet, CommitRenamesEveryMemberTogether) {
  const std::string d = test::scratch_dir("OutputSet.Commit");
  write_file_atomic(d + "/a.txt", "old a");
  {
    OutputSet set({d + "/a.txt", d + "/b.txt"});
    std::thread other([&] { write_file_atomic(d + "/b.txt", "new b"); });
    write_file_atomic(d + "/a.txt", "new a");
    other.join();
    EXPECT_EQ(read_file_text(d + "/a.txt"), "old a");  // nothing replaced before commit
    EXPECT_FALSE(fs::exists(d + "/b.txt"));
    set.commit();
  }
  EXPECT_EQ(read_file_text(d + "/a.txt"), "new a");
  EXPECT_EQ(read_file_text(d + "/b.txt"), "new b");
  EXPECT_EQ(folder_entries(d), (std::vector<std::string>{"a.txt", "b.txt"}));
  write_file_atomic(d + "/c.txt", "direct");  // the set is closed: written at once again
  EXPECT_EQ(read_file_text(d + "/c.txt"), "direct");
}

TEST(OutputSet, FailureRemovesTemporariesAndTheEarlierSet) {
  const std::string d = test::scratch_dir("OutputSet.Failure");
  for (const char* f : {"/a.txt", "/b.txt", "/c.txt"}) write_file_atomic(d + f, "old");
  fs::create_directory(d + "/blocked.txt");
  try {
    OutputSet set({d + "/a.txt", d + "/b.txt", d + "/c.txt", d + "/blocked.txt"});
    write_file_atomic(d + "/a.txt", "new a");
    write_file_atomic(d + "/blocked.txt", "new");
    FAIL() << "a directory at a member's path must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(d + "/blocked.txt"), std::string::npos) << e.what();
  }
  // b.txt and c.txt were never written in the set: their earlier files go too.
  EXPECT_EQ(folder_entries(d), (std::vector<std::string>{"blocked.txt"}));
}

TEST(OutputSet, OnlyOneSetAtATime) {
  OutputSet first;
  EXPECT_THROW(OutputSet second, std::logic_error);
  first.commit();
  OutputSet third;  // after commit another may open
}

TEST(OutputSet, DirectoryAppearingBeforeCommitFailsTheWholeSet) {
  const std::string d = test::scratch_dir("OutputSet.CommitCheck");
  write_file_atomic(d + "/a.txt", "old a");
  OutputSet set({d + "/a.txt", d + "/b.txt"});
  write_file_atomic(d + "/a.txt", "new a");
  write_file_atomic(d + "/b.txt", "new b");
  fs::create_directory(d + "/b.txt");  // after b's write, before the renames
  try {
    set.commit();
    FAIL() << "commit over a directory must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(d + "/b.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(folder_entries(d), (std::vector<std::string>{"b.txt"}));  // no new a, no old a, no temporaries
}
