#include "libcommon/output_set.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"

namespace offsetmesh {
namespace {

// The open set of the process (write_file_atomic runs on post_process's and assess's worker
// threads, so it is not thread-local).
std::atomic<OutputSet*> active_set{nullptr};
std::mutex active_mutex;  // guards the set's lifetime against a concurrent defer_rename

bool is_directory(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(std::filesystem::symlink_status(path, ec));
}

}  // namespace

OutputSet::OutputSet(std::vector<std::string> members) : members_(std::move(members)) {
  std::lock_guard lock(active_mutex);
  if (active_set.load()) throw std::logic_error("OutputSet: another output set is already open");
  active_set.store(this);
}

OutputSet::~OutputSet() {
  if (open_) abort();
}

void OutputSet::add_member(const std::string& path) {
  std::lock_guard lock(mutex_);
  members_.push_back(path);
}

bool OutputSet::defer_rename(const std::string& tmp, const std::string& target) {
  std::lock_guard lock(active_mutex);
  OutputSet* set = active_set.load();
  if (!set) return false;
  if (is_directory(target)) throw InputError(target + ": cannot write: a directory is in the way");
  std::lock_guard set_lock(set->mutex_);
  const auto same = [&](const Pending& p) { return p.target == target; };
  if (std::find_if(set->pending_.begin(), set->pending_.end(), same) == set->pending_.end())
    set->pending_.push_back({tmp, target});
  return true;
}

void OutputSet::close() noexcept {
  std::lock_guard lock(active_mutex);
  if (active_set.load() == this) active_set.store(nullptr);
  open_ = false;
}

void OutputSet::commit() {
  close();  // no further deferral; the lists are ours alone now
  for (const auto& p : pending_)
    if (is_directory(p.target)) {
      const std::string message = p.target + ": cannot write: a directory is in the way";  // abort() clears p
      abort();
      throw InputError(message);
    }
  for (const auto& p : pending_) {
    std::error_code ec;
    std::filesystem::rename(p.tmp, p.target, ec);
    if (ec) {
      const std::string message = p.target + ": cannot replace with the new output: " + ec.message();
      abort();
      throw InputError(message);
    }
  }
  pending_.clear();
}

void OutputSet::abort() noexcept {
  close();
  try {
    std::vector<std::string> targets = members_;
    for (const auto& p : pending_) {
      std::error_code ignored;
      std::filesystem::remove(p.tmp, ignored);
      targets.push_back(p.target);
    }
    pending_.clear();
    std::sort(targets.begin(), targets.end());
    targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
    std::vector<std::filesystem::path> removed;
    for (const auto& t : targets) {
      std::error_code ec;
      const auto status = std::filesystem::symlink_status(t, ec);
      if (ec || !std::filesystem::exists(status) || std::filesystem::is_directory(status)) continue;
      if (std::filesystem::remove(t, ec)) removed.emplace_back(t);
    }
    if (removed.empty()) return;
    // File names only when all lie in one folder (the usual case), else whole paths.
    const auto folder = removed.front().parent_path();
    const bool one_folder = std::all_of(removed.begin(), removed.end(), [&](const auto& p) { return p.parent_path() == folder; });
    std::string list;
    for (const auto& p : removed) list += (list.empty() ? "" : ", ") + (one_folder ? p.filename() : p).string();
    log_warning("outputs not written; removed the earlier run's " + list +
                (one_folder && !folder.empty() ? " in " + folder.string() : std::string()) + " so that no stale set is left");
  } catch (...) {
    // best effort: abort runs on the error path and must not hide the first error
  }
}

}  // namespace offsetmesh
