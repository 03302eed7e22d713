// SHA-256 (FIPS 180-4), written here so that a run's digests need no new library. Used to
// tell whether a run's derived files are still the ones its database recorded, and to
// fingerprint what decides a run's dynamics: integrity against accidents and mix-ups, not a
// signature (whoever can change a file can change its recorded digest too).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace curious::common {

// Incremental: add bytes in any pieces, then take the digest once.
class Sha256 {
 public:
  Sha256();
  void add(std::string_view bytes);
  // The 32-byte digest as 64 lowercase hexadecimal digits. Ends the hashing: a second call,
  // or add() after it, throws std::logic_error.
  std::string hex_digest();

 private:
  void compress(const unsigned char* block);

  std::array<std::uint32_t, 8> state_{};
  std::array<unsigned char, 64> block_{};
  std::size_t block_used_ = 0;
  std::uint64_t total_bytes_ = 0;
  bool finished_ = false;
};

// The digest of `bytes`, 64 lowercase hexadecimal digits.
std::string sha256_hex(std::string_view bytes);

// The digest of a file's bytes; throws std::runtime_error naming the file if it cannot be
// read.
std::string sha256_file_hex(const std::string& path);

}  // namespace curious::common
