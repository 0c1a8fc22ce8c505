#pragma once
// An output folder belongs to the user: a run holds a lock on it for as long as it writes there
// (a second run into the same folder is refused, naming the process that holds it), and it
// deletes only the files it made itself: the temporaries of its own atomic writes, matched by
// their exact name pattern, never a user's ".notes.tmp" or ".thesis.tmp.docx".
#include <blastgran/core/error.hpp>
#include <blastgran/io/atomic_file.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>

namespace blastgran::io {

/// True for the name of a temporary that write_file_atomic() makes for `target`:
/// "." + target + ".tmp." + six characters of mkstemp (letters and digits).
inline bool is_atomic_temporary_of(std::string_view name, std::string_view target) {
  constexpr std::string_view infix = ".tmp.";
  if (name.size() != 1 + target.size() + infix.size() + 6 || name.front() != '.') return false;
  if (name.substr(1, target.size()) != target || name.substr(1 + target.size(), infix.size()) != infix)
    return false;
  for (char c : name.substr(name.size() - 6))
    if (!std::isalnum(static_cast<unsigned char>(c))) return false;
  return true;
}

/// The leaf name of an atomic write's temporary (".summary.json.tmp.Ab3xYz" -> "summary.json"),
/// or "" if `name` does not have that form.
inline std::string atomic_temporary_target(std::string_view name) {
  constexpr std::string_view infix = ".tmp.";
  if (name.size() < 1 + 1 + infix.size() + 6 || name.front() != '.') return {};
  const std::string_view target = name.substr(1, name.size() - 1 - infix.size() - 6);
  return is_atomic_temporary_of(name, target) ? std::string(target) : std::string();
}

/// Removes from `folder` the temporaries that killed atomic writes of the files
/// `is_our_output(target)` accepts left behind; nothing else. Returns how many went.
template <class IsOurOutput>
int remove_own_temporaries(const std::filesystem::path& folder, IsOurOutput is_our_output) {
  int removed = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::string target = atomic_temporary_target(entry.path().filename().string());
    if (target.empty() || !is_our_output(std::string_view(target))) continue;
    if (entry.is_regular_file(error) && !entry.is_symlink(error) &&
        std::filesystem::remove(entry.path(), error))
      ++removed;
  }
  return removed;
}

/// An exclusive lock on an output folder (flock on FOLDER/.blastgran.lock, which holds the
/// owner's pid). The kernel drops the lock when the process ends, however it ends, so a
/// killed run never leaves a folder locked; the file itself is removed on a normal release.
class FolderLock {
 public:
  static constexpr std::string_view file_name = ".blastgran.lock";

  /// Locks `folder` (created if needed) or throws InputError naming the pid that holds it.
  explicit FolderLock(const std::filesystem::path& folder) : path_(folder / file_name) {
    ensure_folder(folder);
    for (int attempt = 0; attempt < 8; ++attempt) {
      fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
      require(fd_ >= 0, "cannot lock output folder '{}': cannot open '{}' ({})", folder.string(),
              path_.string(), std::strerror(errno));
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int lock_errno = errno;
        const std::string holder = read_holder();
        release_fd();
        require(lock_errno != EWOULDBLOCK,
                "output folder '{}' is in use by another blastgran run (pid {}); wait for it to end or "
                "choose another --out",
                folder.string(), holder.empty() ? std::string("unknown") : holder);
        fail("cannot lock output folder '{}': {}", folder.string(), std::strerror(lock_errno));
      }
      // A releasing owner may have removed the file between our open and our lock: the lock is
      // only ours if the path still names the file we locked.
      struct stat by_fd {
      }, by_path{};
      if (::fstat(fd_, &by_fd) == 0 && ::stat(path_.c_str(), &by_path) == 0 &&
          by_fd.st_ino == by_path.st_ino && by_fd.st_dev == by_path.st_dev) {
        const std::string pid = std::to_string(::getpid()) + "\n";
        if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
        return;
      }
      release_fd();
    }
    fail("cannot lock output folder '{}': its lock file keeps changing", folder.string());
  }

  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() {
    if (fd_ < 0) return;
    ::unlink(path_.c_str());  // while still locked: a waiting run then retries on a new file
    release_fd();
  }

 private:
  std::string read_holder() const {
    char buffer[32] = {};
    const ssize_t got = ::pread(fd_, buffer, sizeof buffer - 1, 0);
    std::string pid;
    for (ssize_t k = 0; k < got && std::isdigit(static_cast<unsigned char>(buffer[k])); ++k) pid += buffer[k];
    return pid;
  }
  void release_fd() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace blastgran::io
