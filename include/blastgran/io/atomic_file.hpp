#pragma once
// Atomic file output: the content goes to a temporary file in the target's own folder, is
// flushed to disk (fsync) and then renamed over the target. A reader (or a crash) never sees
// a half-written file: the target holds either its old content or the complete new one.
// POSIX only (mkstemp, fsync, rename), which is what the project runs on.
#include <blastgran/core/error.hpp>
#include <blastgran/io/read_file.hpp>  // read_file, the reading counterpart

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::io {

namespace detail {

/// Writes all of `data` to `fd`, retrying short writes; false on error (errno is set).
inline bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t written = ::write(fd, data.data(), data.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(written));
  }
  return true;
}

/// Makes the rename itself durable by syncing the folder (best effort: some file systems refuse).
inline void sync_folder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace detail

/// Replaces the file at `path` with `content`, atomically. Throws InputError naming the path
/// if the folder does not exist or is not writable, or if the disk is full.
inline void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  require(!path.filename().empty(), "cannot write '{}': the path names a folder, not a file", path.string());
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::string leaf(".");             // hidden temporary next to the target (built stepwise: GCC 12's
  leaf += path.filename().string();  // -Wrestrict misfires on "." + string)
  leaf += ".tmp.XXXXXX";
  const std::string pattern = (folder / leaf).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    fail("cannot write '{}': cannot create a file in folder '{}' ({})", path.string(), folder.string(),
         std::strerror(errno));
  const std::string temp(name.data());
  // mkstemp creates mode 0600; give results the usual rw-r--r-- (umask() is process-global and
  // racy to query, so a fixed mode is used).
  ::fchmod(fd, 0644);
  const bool ok = detail::write_all(fd, content) && ::fsync(fd) == 0;
  const int write_errno = errno;
  const bool closed = ::close(fd) == 0;
  if (!ok || !closed) {
    ::unlink(temp.c_str());
    fail("cannot write '{}': {}", path.string(), std::strerror(ok ? errno : write_errno));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int rename_errno = errno;
    ::unlink(temp.c_str());
    fail("cannot write '{}': rename failed ({})", path.string(), std::strerror(rename_errno));
  }
  detail::sync_folder(folder);
}

/// Same, with the content produced by `writer` into a stream (convenient for large text).
inline void write_file_atomic(const std::filesystem::path& path,
                              const std::function<void(std::ostream&)>& writer) {
  std::ostringstream buffer;
  writer(buffer);
  write_file_atomic(path, std::string_view(buffer.view()));
}

/// Creates `folder` (and its parents) if needed and checks that a file can be created in it
/// (so that a run fails before its work, not when it writes its results); InputError naming
/// the folder and the reason when that fails.
inline void ensure_folder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  require(!error && std::filesystem::is_directory(folder), "cannot create output folder '{}': {}",
          folder.string(), error ? error.message() : std::string("a file of that name exists"));
  const std::string pattern = (folder / ".blastgran-write-test.XXXXXX").string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  require(fd >= 0, "cannot write to output folder '{}': {}", folder.string(), std::strerror(errno));
  ::close(fd);
  ::unlink(name.data());
}

}  // namespace blastgran::io
