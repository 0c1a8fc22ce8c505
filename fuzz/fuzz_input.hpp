#pragma once
// Shared by the checkpoint fuzzers: the first byte picks the mode. Even: the rest is a whole
// checkpoint file. Odd: the rest is a payload, wrapped here in a valid container header (magic,
// version, size, checksum) so that mutations get past the checksum to the readers behind it.
#include <blastgran/io/checkpoint.hpp>

#include <cstdint>
#include <string>

namespace blastgran::fuzz {

inline std::string checkpoint_file_from(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (!(data[0] & 1)) return bytes;
  io::BinaryWriter header;
  header.value(io::checkpoint_version);
  header.value<std::uint64_t>(bytes.size());
  header.value(io::fnv1a64(bytes));
  return std::string(io::checkpoint_magic) + header.bytes() + bytes;
}

}  // namespace blastgran::fuzz
