// SplitMix64: the stream and the hash give the reference generator's numbers (Vigna's
// splitmix64.c seeded with 0 and 1234567), so every seeded stream built on it stays the same.
#include "common/base/split_mix64.h"

#include <gtest/gtest.h>

namespace dronerl {
namespace {

TEST(SplitMix64Test, StreamFromZeroMatchesTheReference) {
  SplitMix64 stream(0);
  EXPECT_EQ(stream.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(stream.Next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(stream.Next(), 0x06c45d188009454fULL);
}

TEST(SplitMix64Test, StreamFromASeedMatchesTheReference) {
  SplitMix64 stream(1234567);
  EXPECT_EQ(stream.Next(), 6457827717110365317ULL);
  EXPECT_EQ(stream.Next(), 3203168211198807973ULL);
}

TEST(SplitMix64Test, HashIsTheFirstValueOfTheSeedsStream) {
  for (uint64_t seed : {0ULL, 1ULL, 42ULL, 0xffffffffffffffffULL}) {
    SplitMix64 stream(seed);
    EXPECT_EQ(SplitMix64::Hash(seed), stream.Next()) << seed;
  }
  static_assert(SplitMix64::Hash(0) == 0xe220a8397b1dcdafULL);
}

}  // namespace
}  // namespace dronerl
