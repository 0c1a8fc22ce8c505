#pragma once
// Gzip files decompressed in memory with zlib (no shell, no gzip binary), with a bound on the
// DECOMPRESSED size: a gzip bomb (a few kB that inflate to gigabytes) is refused once its
// output passes the limit, without holding that output in memory. Concatenated gzip members (what `cat
// a.gz b.gz` or pigz make) are read one after another, as gzip -dc does.
#include <blastgran/core/error.hpp>
#include <blastgran/io/read_file.hpp>

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace blastgran::io {

namespace detail {

inline bool has_gzip_magic(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

/// Ends a zlib stream when it goes out of scope.
struct InflateEnder {
  z_stream* stream;
  ~InflateEnder() { inflateEnd(stream); }
};

}  // namespace detail

namespace detail {

/// Inflates the gzip members in `compressed` and hands the output to `sink(bytes, count)` in
/// chunks of at most 64 KiB; returns the total. InputError (naming `name`) for data that is not
/// gzip, is cut short, or inflates to more than `max_bytes`.
template <class Sink>
std::uint64_t inflate_gzip(std::string_view compressed, std::uint64_t max_bytes, const std::string& name,
                           Sink&& sink) {
  require(has_gzip_magic(compressed), "{} is not a valid gzip file (no gzip header)", name);
  z_stream stream{};
  require(inflateInit2(&stream, 16 + MAX_WBITS) == Z_OK, "cannot decompress {}: zlib initialisation failed",
          name);  // 16 + MAX_WBITS: a gzip wrapper, the largest window
  const InflateEnder ender{&stream};
  char chunk[1 << 16];
  std::uint64_t total = 0;  // bytes of output
  while (true) {
    // zlib counts in uInt: feed at most 1 GiB of input per call.
    const std::size_t feed = std::min<std::size_t>(compressed.size(), std::size_t(1) << 30);
    stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
    stream.avail_in = uInt(feed);
    stream.next_out = reinterpret_cast<Bytef*>(chunk);
    stream.avail_out = uInt(sizeof chunk);
    const int status = inflate(&stream, Z_NO_FLUSH);
    const std::size_t produced = sizeof chunk - stream.avail_out;
    compressed.remove_prefix(feed - stream.avail_in);
    total += produced;
    require(total <= max_bytes, "{} decompresses to more than the limit of {} bytes (a gzip bomb?)", name,
            max_bytes);
    sink(static_cast<const char*>(chunk), produced);
    if (status == Z_STREAM_END) {
      if (compressed.empty()) return total;
      // Another member follows (concatenated files); anything else is trailing garbage.
      require(has_gzip_magic(compressed), "{} is not a valid gzip file ({} bytes of trailing garbage)", name,
              compressed.size());
      require(inflateReset(&stream) == Z_OK, "cannot decompress {}: zlib reset failed", name);
      continue;
    }
    require(status == Z_OK || status == Z_BUF_ERROR, "{} is not a valid gzip file ({})", name,
            stream.msg ? stream.msg : "corrupt data");
    // Output space left with all input consumed: the stream ends before its end marker.
    require(!(compressed.empty() && stream.avail_out != 0),
            "{} is not a valid gzip file (truncated: the data ends before the gzip trailer)", name);
  }
}

}  // namespace detail

/// Decompresses the gzip data `compressed`; `name` names it in errors. InputError if it is not
/// gzip data, is cut short, or inflates to more than `max_bytes`. Two passes: the first only
/// counts (a bomb is refused without holding its output), the second fills a buffer of the
/// exact size. Pure (no I/O).
inline std::string gunzip(std::string_view compressed, std::uint64_t max_bytes, const std::string& name) {
  const std::uint64_t size =
      detail::inflate_gzip(compressed, max_bytes, name, [](const char*, std::size_t) {});
  std::string out;
  out.reserve(std::size_t(size));
  detail::inflate_gzip(compressed, max_bytes, name,
                       [&out](const char* bytes, std::size_t count) { out.append(bytes, count); });
  return out;
}

/// Reads and decompresses the gzip file at `path`: the file itself (regular, at most
/// `max_bytes`) and its content (at most `max_bytes`) are bounded. `what` names the kind.
inline std::string read_gzip_file(const std::filesystem::path& path, std::uint64_t max_bytes,
                                  std::string_view what) {
  return gunzip(read_regular_file(path, max_bytes, what), max_bytes, detail::named(what, path));
}

}  // namespace blastgran::io
