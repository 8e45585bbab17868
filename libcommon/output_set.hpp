// All-or-nothing output sets: a tool that writes several files (post_process's grid and exports,
// fem2d's solution and VTK files, assess's density and pictures) either replaces every one of
// them or leaves none of its set behind. write_file_atomic makes each FILE whole; an OutputSet
// makes the SET whole.
//
// While an OutputSet is open, write_file_atomic (from any thread of the process) writes each file
// to its temporary "<path>.tmp.<pid>" as before but defers the rename. commit() renames them all
// once every write has succeeded. When a write or a rename fails, or the set is destroyed without
// commit(), every temporary is removed AND every member's earlier file (the members named to the
// constructor or add_member, and every file written in the set) is removed too: an earlier run's
// outputs beside a failure would look current. A directory standing at a member's path is left
// alone (it is what blocked the write).
//
// One OutputSet at a time per process; "-" (stdout) is written at once and is not a member.
#pragma once

#include <mutex>
#include <string>
#include <vector>

namespace offsetmesh {

class OutputSet {
 public:
  // members: every path the set may write (planned up front, so that an earlier run's file of a
  // member not yet written when a failure comes is removed too). Throws std::logic_error when
  // another set is open.
  explicit OutputSet(std::vector<std::string> members = {});
  ~OutputSet();  // not committed: abort()
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Plans one more member (thread-safe).
  void add_member(const std::string& path);

  // Renames every written temporary over its target, after checking that no target is a
  // directory. On failure the set is aborted and InputError names the file that failed. After
  // commit (or abort) the set is closed and write_file_atomic writes directly again.
  void commit();

  // Removes every temporary and every member's file (not directories); closes the set. Logs a
  // warning listing the earlier outputs it removed. Never throws.
  void abort() noexcept;

  // Called by write_file_atomic: records tmp -> target when a set is open, and returns false when
  // none is (then the caller renames at once). Throws InputError when a directory stands at target.
  static bool defer_rename(const std::string& tmp, const std::string& target);

 private:
  struct Pending {
    std::string tmp;
    std::string target;
  };
  void close() noexcept;

  std::mutex mutex_;
  std::vector<std::string> members_;
  std::vector<Pending> pending_;
  bool open_ = true;
};

}  // namespace offsetmesh
