#pragma once
// Checkpoint files: a versioned, checksummed binary container for restartable state.
//
//   "BLASTGRAN-CHECKPOINT\n" | u32 format version | u64 payload bytes | u64 FNV-1a of payload | payload
//
// Written atomically (temporary file + rename). A file with another magic, a newer version, a
// size that does not match or a wrong checksum is refused with a one-line InputError; so is a
// path that is not a regular file (/dev/zero, a FIFO) or a file above max_checkpoint_bytes.
#include <blastgran/core/error.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/read_file.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace blastgran::io {

inline constexpr std::string_view checkpoint_magic = "BLASTGRAN-CHECKPOINT\n";
// 2: charge mesh inner fraction and grading; 3: tangential history in single precision, grain
// masses kept as their inverses only, images as (owner, transform); 4: the DEM state holds the
// remote ghosts of a part of a decomposed scene and their contact list.
inline constexpr std::uint32_t checkpoint_version = 4;
/// Largest checkpoint file read [bytes]: far above the largest scene the driver runs (a scene
/// checkpoint takes a few hundred bytes per grain and contact).
inline constexpr std::uint64_t max_checkpoint_bytes = 4 * gib;

/// Types stored as raw bytes: trivially copyable ones and fixed-size Eigen matrices (whose copy
/// is a plain copy of their coefficients, though the standard trait does not say so).
template <class T>
struct is_bitwise : std::is_trivially_copyable<T> {};
template <class S, int R, int C, int O, int MR, int MC>
struct is_bitwise<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0)> {};
template <class T>
inline constexpr bool is_bitwise_v = is_bitwise<T>::value;

inline std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

/// Appends trivially copyable values and vectors of them to a byte buffer.
class BinaryWriter {
 public:
  template <class T>
  void value(const T& v) {
    static_assert(is_bitwise_v<T>, "BinaryWriter::value needs a trivially copyable type");
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vector(const std::vector<T>& v) {
    static_assert(is_bitwise_v<T>, "BinaryWriter::vector needs trivially copyable elements");
    value<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void string(std::string_view s) {
    value<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  /// A named, sized section: its name, its size in bytes (uint64), then what `write_body(*this)`
  /// writes; BinaryReader::section reads it back within exactly those bytes.
  template <class F>
  void section(std::string_view name, F&& write_body) {
    string(name);
    const std::size_t size_at = bytes_.size();
    value<std::uint64_t>(0);
    write_body(*this);
    const std::uint64_t size = bytes_.size() - size_at - sizeof(std::uint64_t);
    std::memcpy(bytes_.data() + size_at, &size, sizeof(size));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads what BinaryWriter wrote; running past the end is an InputError naming the source.
class BinaryReader {
 public:
  BinaryReader(std::string bytes, std::string source)
      : bytes_(std::move(bytes)), source_(std::move(source)) {}
  template <class T>
  T value() {
    static_assert(is_bitwise_v<T>);
    if constexpr (std::is_same_v<T, bool>) {  // any byte but 0 or 1 is not a bool (and UB to load)
      const auto byte = value<std::uint8_t>();
      require(byte <= 1, "checkpoint '{}' is corrupt: flag byte {} at offset {} is neither 0 nor 1", source_,
              byte, at_ - 1);
      return byte == 1;
    }
    need(sizeof(T));
    T v;
    std::memcpy(static_cast<void*>(&v), bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class T>
  void vector(std::vector<T>& v) {
    static_assert(is_bitwise_v<T>);
    const auto n = value<std::uint64_t>();
    require(n <= (limit_ - at_) / std::max<std::size_t>(1, sizeof(T)),
            "checkpoint '{}' is corrupt: an array of {} entries does not fit in the file", source_, n);
    v.resize(std::size_t(n));
    need(v.size() * sizeof(T));
    if (v.empty()) return;  // (memcpy to the null data() of an empty vector is undefined)
    std::memcpy(static_cast<void*>(v.data()), bytes_.data() + at_, v.size() * sizeof(T));
    at_ += v.size() * sizeof(T);
  }
  std::string string() {
    const auto n = value<std::uint64_t>();
    need(std::size_t(n));
    std::string s = bytes_.substr(at_, std::size_t(n));
    at_ += std::size_t(n);
    return s;
  }
  /// Reads the section `name` that BinaryWriter::section wrote: `read_body(*this)` may read only
  /// within it and must read all of it; InputError naming the section otherwise.
  template <class F>
  void section(std::string_view name, F&& read_body) {
    const std::size_t start = at_;
    const std::string found = string();
    require(found == name, "checkpoint '{}' is corrupt: section '{}' expected at offset {}, found '{}'",
            source_, name, start, found.size() <= 64 ? found : found.substr(0, 64) + "...");
    const auto size = value<std::uint64_t>();
    require(size <= limit_ - at_,
            "checkpoint '{}' is corrupt: section '{}' of {} bytes does not fit in the file", source_, name,
            size);
    const std::size_t outer = limit_, end = at_ + std::size_t(size);
    limit_ = end;
    read_body(*this);
    require(at_ == end, "checkpoint '{}' is corrupt: section '{}' holds {} bytes, {} were read", source_,
            name, size, at_ - (end - std::size_t(size)));
    limit_ = outer;
  }
  bool done() const { return at_ == bytes_.size(); }
  const std::string& source() const { return source_; }

 private:
  void need(std::size_t n) const {
    require(n <= limit_ - at_,  // (not at_ + n: a corrupt size near 2^64 would wrap)
            "checkpoint '{}' is truncated or corrupt (needs {} more bytes at offset {})", source_, n, at_);
  }
  std::string bytes_, source_;
  std::size_t at_ = 0;
  std::size_t limit_ = bytes_.size();  // the end of the section being read (or of the file)
};

inline void write_checkpoint(const std::filesystem::path& path, const BinaryWriter& payload) {
  std::string out(checkpoint_magic);
  const auto& body = payload.bytes();
  BinaryWriter header;
  header.value(checkpoint_version);
  header.value<std::uint64_t>(body.size());
  header.value(fnv1a64(body));
  out += header.bytes();
  out += body;
  write_file_atomic(path, out);
}

/// Checks the header, size and checksum of a checkpoint's bytes; `name` names it in errors.
/// Pure (no I/O), so that it can be fuzzed.
inline BinaryReader parse_checkpoint(std::string file, const std::string& name) {
  require(file.size() >= checkpoint_magic.size() + 20 &&
              file.compare(0, checkpoint_magic.size(), checkpoint_magic) == 0,
          "'{}' is not a blastgran checkpoint (no BLASTGRAN-CHECKPOINT header)", name);
  BinaryReader header(file.substr(checkpoint_magic.size(), 20), name);
  const auto version = header.value<std::uint32_t>();
  const auto size = header.value<std::uint64_t>();
  const auto sum = header.value<std::uint64_t>();
  require(version == checkpoint_version,
          "checkpoint '{}' has format version {}; this blastgran reads version {}", name, version,
          checkpoint_version);
  std::string body = std::move(file);  // (no copy of a file of gigabytes)
  body.erase(0, checkpoint_magic.size() + 20);
  require(body.size() == size, "checkpoint '{}' is truncated: {} payload bytes of {}", name, body.size(),
          size);
  require(fnv1a64(body) == sum, "checkpoint '{}' is corrupt: checksum mismatch", name);
  return BinaryReader(std::move(body), name);
}

/// Reads and checks the checkpoint file at `path` (a regular file of at most `max_bytes`).
inline BinaryReader read_checkpoint(const std::filesystem::path& path,
                                    std::uint64_t max_bytes = max_checkpoint_bytes) {
  return parse_checkpoint(read_regular_file(path, max_bytes, "checkpoint"), path.string());
}

}  // namespace blastgran::io
