#include "output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace agdds::recorder {

OutputLock::OutputLock(const std::string& output_path) : lock_path_(output_path + ".lock") {
  // The owner unlinks the file on release; a lock taken on an unlinked file would lock nothing, so
  // after locking check that the path still names the file we hold, else try again.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw std::runtime_error("cannot create the lock file " + lock_path_ + ": " + std::strerror(errno) +
                               " (does the folder of -o exist?)");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char pid[32] = {};
      const ssize_t n = ::pread(fd, pid, sizeof(pid) - 1, 0);
      ::close(fd);
      if (err == EWOULDBLOCK) {
        std::string holder = n > 0 ? std::string(pid, static_cast<size_t>(n)) : std::string("?");
        while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
        throw std::runtime_error(output_path + " is being written by another agdds_record (pid " + holder + ", lock " +
                                 lock_path_ + "); choose another -o, or stop that recorder first");
      }
      throw std::runtime_error("cannot lock " + lock_path_ + ": " + std::strerror(err));
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        // The pid is only for the other recorder's message; the lock itself holds.
      }
      fd_ = fd;
      return;
    }
    ::close(fd);  // unlinked by its previous owner meanwhile: take the new one
  }
  throw std::runtime_error("cannot lock " + lock_path_ + ": it keeps being replaced");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still holding it, so no one locks the file being removed
  ::close(fd_);
}

}  // namespace agdds::recorder
