// SHA-256 against the published test vectors of FIPS 180-2 (appendix B) and the empty
// message, whole and in pieces that cross the 64-byte blocks and the padding's boundary.
#include "common/sha256.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace curious::common {
namespace {

constexpr const char* kTwoBlocks = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";

TEST(Sha256, Fips180OneBlockMessage) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, Fips180MultiBlockMessage) {
  EXPECT_EQ(sha256_hex(kTwoBlocks),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, Fips180LongMessageOfAMillionA) {
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, EmptyMessage) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, PiecesGiveTheDigestOfTheWhole) {
  const std::string message = std::string(kTwoBlocks) + std::string(200, 'x');
  for (std::size_t piece : {1u, 3u, 55u, 56u, 63u, 64u, 65u}) {
    Sha256 hash;
    for (std::size_t at = 0; at < message.size(); at += piece) {
      hash.add(std::string_view(message).substr(at, piece));
    }
    EXPECT_EQ(hash.hex_digest(), sha256_hex(message)) << "pieces of " << piece;
  }
}

TEST(Sha256, OneChangedByteChangesTheDigest) { EXPECT_NE(sha256_hex("abc"), sha256_hex("abd")); }

TEST(Sha256, AFileHashesAsItsBytes) {
  const std::string path = ::testing::TempDir() + "sha256_" + std::to_string(getpid());
  {
    std::ofstream out(path, std::ios::binary);
    out << kTwoBlocks;
  }
  EXPECT_EQ(sha256_file_hex(path), sha256_hex(kTwoBlocks));
  std::filesystem::remove(path);
  EXPECT_THROW(sha256_file_hex(path), std::runtime_error);
}

TEST(Sha256, TheDigestIsTakenOnce) {
  Sha256 hash;
  hash.add("abc");
  hash.hex_digest();
  EXPECT_THROW(hash.hex_digest(), std::logic_error);
  EXPECT_THROW(hash.add("d"), std::logic_error);
}

}  // namespace
}  // namespace curious::common
