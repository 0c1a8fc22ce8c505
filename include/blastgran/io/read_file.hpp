#pragma once
// Bounded reads of input files. Every reader of user input goes through read_regular_file: it
// follows symlinks, refuses anything but a regular file (a folder, /dev/zero, /dev/urandom, a
// FIFO, a socket) before reading a byte, refuses a file larger than the size its format allows,
// and reads at most that many bytes plus one (a file that grows while it is read, or a /proc
// file whose size stat() reports as 0, cannot make it read more). Errors are one line naming
// the file, the size and the limit. POSIX only (stat, open, read).
#include <blastgran/core/error.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>

namespace blastgran::io {

inline constexpr std::uint64_t kib = std::uint64_t(1) << 10;  // bytes
inline constexpr std::uint64_t mib = std::uint64_t(1) << 20;  // bytes
inline constexpr std::uint64_t gib = std::uint64_t(1) << 30;  // bytes

/// Limit of read_file (files without a format-specific limit, e.g. in tests) [bytes].
inline constexpr std::uint64_t default_max_read_bytes = 1 * gib;

namespace detail {

/// "config file '/x'" or, for an unnamed kind of file, "'/x'".
inline std::string named(std::string_view what, const std::filesystem::path& path) {
  std::string out(what);
  if (!out.empty()) out += ' ';
  return out + "'" + path.string() + "'";
}

/// "cannot read config file '/x': <the reason errno gives>" (errno read first, before any call
/// that may change it).
[[noreturn]] inline void fail_errno(std::string_view what, const std::filesystem::path& path) {
  const int error = errno;
  fail("cannot read {}: {}", named(what, path), std::strerror(error));
}

/// What a non-regular file is, for error messages.
inline const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

/// Refuses a non-regular file and one above `max_bytes`; `info` is its stat() or fstat().
inline void check_regular_file(const struct stat& info, const std::filesystem::path& path,
                               std::uint64_t max_bytes, std::string_view what) {
  require(S_ISREG(info.st_mode), "{} is not a regular file ({})", named(what, path), file_kind(info.st_mode));
  require(std::uint64_t(info.st_size) <= max_bytes, "{} holds {} bytes, more than the limit of {} bytes",
          named(what, path), std::uint64_t(info.st_size), max_bytes);
}

/// Closes a file descriptor when it goes out of scope.
struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};

}  // namespace detail

/// The whole content of the regular file at `path` (symlinks followed), if it holds at most
/// `max_bytes`; `what` ("config file", "LAMMPS data file", or "") names the kind of file in
/// errors. InputError if the file is missing, unreadable, not a regular file or too large.
inline std::string read_regular_file(const std::filesystem::path& path, std::uint64_t max_bytes,
                                     std::string_view what) {
  struct stat info {};
  // stat() first: opening a FIFO would block, opening a device can have side effects.
  if (::stat(path.c_str(), &info) != 0) detail::fail_errno(what, path);
  detail::check_regular_file(info, path, max_bytes, what);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) detail::fail_errno(what, path);
  const detail::FdCloser closer{fd};
  // The path may have been replaced between stat() and open(): what counts is the open file.
  if (::fstat(fd, &info) != 0) detail::fail_errno(what, path);
  detail::check_regular_file(info, path, max_bytes, what);
  std::string content;
  content.resize(std::size_t(std::min<std::uint64_t>(std::uint64_t(info.st_size), max_bytes) + 1));
  std::uint64_t got = 0;
  while (got <= max_bytes) {
    if (got == content.size()) content.resize(std::size_t(std::min(2 * got, max_bytes + 1)));
    const ssize_t n = ::read(fd, content.data() + got, content.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) detail::fail_errno(what, path);
    if (n == 0) break;
    got += std::uint64_t(n);
  }
  require(got <= max_bytes, "{} holds more than the limit of {} bytes", detail::named(what, path), max_bytes);
  content.resize(std::size_t(got));
  return content;
}

/// Reads a whole regular file of at most `max_bytes`; InputError naming the path otherwise.
inline std::string read_file(const std::filesystem::path& path,
                             std::uint64_t max_bytes = default_max_read_bytes) {
  return read_regular_file(path, max_bytes, "");
}

}  // namespace blastgran::io
