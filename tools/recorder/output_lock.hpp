#pragma once
// An exclusive lock on a recording's output, held for the recorder's whole run: an flock on
// "<output>.lock" next to it. A second agdds_record with the same -o would truncate and interleave
// writes into the first one's file (a corrupt summary), so it must refuse before opening it.
// The lock file holds the owner's pid (for the message) and is removed by its owner on release.

#include <string>

namespace agdds::recorder {

class OutputLock {
 public:
  /// Takes the lock or throws std::runtime_error saying who holds it (or why the lock file
  /// cannot be made). Never blocks.
  explicit OutputLock(const std::string& output_path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::string& lock_path() const { return lock_path_; }

 private:
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace agdds::recorder
