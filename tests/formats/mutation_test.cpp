// Damaged files: whatever the damage, a reader either reads the file or throws InputError naming
// it; never another exception, never a crash (the fast parser and the plain one must both hold).
#include <gtest/gtest.h>

#include <random>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "tests/formats/format_samples.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

constexpr int mutations_per_kind = 150;

TEST(FormatMutations, ReadersFailOnlyWithInputError) {
  std::mt19937 rng(20261214);
  const std::string dir = scratch_dir("formats_mutations");
  const std::string alphabet = "[]{},:\"-.0123456789eE+ntrufals \\";
  for (const std::string kind : all_kinds) {
    const std::string good = dir + "/good-" + kind + ".json";
    write_sample(kind, good);
    const std::string text = read_file_text(good);
    for (int m = 0; m < mutations_per_kind; ++m) {
      std::string damaged = text;
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, damaged.size() - 1)(rng);
      switch (m % 3) {
        case 0: damaged.resize(at); break;
        case 1: damaged[at] = alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)]; break;
        default: damaged.erase(at, 1); break;
      }
      const std::string path = dir + "/" + kind + ".json";
      write_file_atomic(path, damaged);
      try {
        read_with(kind, path);
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << kind << " mutation " << m << " at byte " << at << ": " << e.what() << "\n" << damaged;
      }
    }
  }
}

}  // namespace
}  // namespace offsetmesh::test
