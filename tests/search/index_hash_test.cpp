// The index checksum (XXH64, seed 0) against published-algorithm values.

#include "search/index_hash.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace motionsim::detail {
namespace {

std::vector<unsigned char> pattern(std::size_t size) {
  std::vector<unsigned char> bytes(size);
  for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<unsigned char>((i * 31 + 7) & 0xff);
  return bytes;
}

TEST(IndexHash, KnownValues) {
  // The empty input and "abc" are the reference implementation's documented
  // sanity values; the others were computed with Debian's libxxhash 0.8.1
  // (XXH64, seed 0) on bytes (i * 31 + 7) mod 256, lengths chosen to reach
  // every tail path (1-byte, 4-byte and 8-byte steps, the 32-byte stripes).
  EXPECT_EQ(xxhash64("", 0), 0xEF46DB3751D8E999ULL);
  EXPECT_EQ(xxhash64("abc", 3), 0x44BC2CF5AD770999ULL);
  const std::vector<unsigned char> bytes = pattern(1000);
  const std::pair<std::size_t, std::uint64_t> known[] = {
      {1, 0xa96c7f0ce858bbb7ULL},  {3, 0x56e6957632a487f9ULL},   {4, 0xc60d15b1e3ff8f04ULL},
      {5, 0x808815858624dd4eULL},  {8, 0x3da5c7aa269683e0ULL},   {12, 0x8fe8ab1c1fd0666eULL},
      {31, 0x4a74f3a1a39ad4a1ULL}, {32, 0x8d57d6a4671cc43dULL},  {33, 0x62c9fd21ed857664ULL},
      {64, 0x7bbabbc45729d17eULL}, {100, 0xefa0ad2d3e70c151ULL}, {1000, 0x99594f4828043d35ULL},
  };
  for (const auto& [size, hash] : known) EXPECT_EQ(xxhash64(bytes.data(), size), hash) << size;
  EXPECT_EQ(xxhash64(bytes.data(), 100, 0x9E3779B185EBCA87ULL), 0xe10cfef3a9a0a5c5ULL);
}

TEST(IndexHash, AgreesWithTheSystemLibraryWhenPresent) {
  // Differential check against libxxhash.so.0 (Debian package libxxhash0,
  // present on most systems but not a dependency of the project).
  void* library = ::dlopen("libxxhash.so.0", RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr)
    GTEST_SKIP() << "libxxhash.so.0 not installed; the known values above still apply";
  using Xxh64 = unsigned long long (*)(const void*, std::size_t, unsigned long long);
  const auto reference = reinterpret_cast<Xxh64>(::dlsym(library, "XXH64"));
  ASSERT_NE(reference, nullptr);
  std::mt19937_64 random(7);
  std::vector<unsigned char> bytes(4096);
  for (unsigned char& b : bytes) b = static_cast<unsigned char>(random());
  for (std::size_t size = 0; size <= 300; ++size) {
    for (std::size_t shift : {0, 1, 3, 7}) {
      ASSERT_EQ(xxhash64(bytes.data() + shift, size), reference(bytes.data() + shift, size, 0))
          << size << " " << shift;
    }
  }
  EXPECT_EQ(xxhash64(bytes.data(), bytes.size(), 42), reference(bytes.data(), bytes.size(), 42));
  ::dlclose(library);
}

TEST(IndexHash, EveryBitFlipChangesTheHash) {
  std::vector<unsigned char> bytes = pattern(200);
  const std::uint64_t original = xxhash64(bytes.data(), bytes.size());
  for (std::size_t bit = 0; bit < bytes.size() * 8; ++bit) {
    bytes[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
    EXPECT_NE(xxhash64(bytes.data(), bytes.size()), original) << bit;
    bytes[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
  }
}

}  // namespace
}  // namespace motionsim::detail
