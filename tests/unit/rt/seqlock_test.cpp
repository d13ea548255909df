// Seqlock: store/load round trip, generations, odd sizes (single thread).
#include "rt/seqlock.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace ssl::rt {
namespace {

struct Odd {  // 13 bytes of payload: not a multiple of the 8-byte word
  std::uint8_t bytes[13];
};

TEST(Seqlock, InitialValueIsDefaultWithGenerationZero) {
  Seqlock<double> s;
  std::uint64_t gen = 99;
  double v = -1.0;
  ASSERT_TRUE(s.tryLoad(&v, &gen));
  EXPECT_EQ(v, 0.0);
  EXPECT_EQ(gen, 0U);
  EXPECT_EQ(s.generation(), 0U);
}

TEST(Seqlock, LoadReturnsTheLastStoreAndCountsStores) {
  Seqlock<double> s;
  s.store(1.5);
  s.store(-2.25);
  std::uint64_t gen = 0;
  EXPECT_EQ(s.load(&gen), -2.25);
  EXPECT_EQ(gen, 2U);
  EXPECT_EQ(s.generation(), 2U);
}

TEST(Seqlock, CopiesValuesThatAreNotWholeWords) {
  Seqlock<Odd> s;
  Odd in{};
  for (std::uint8_t i = 0; i < 13; ++i) in.bytes[i] = static_cast<std::uint8_t>(200 + i);
  s.store(in);
  const Odd out = s.load();
  for (int i = 0; i < 13; ++i) EXPECT_EQ(out.bytes[i], in.bytes[i]) << i;
}

}  // namespace
}  // namespace ssl::rt
