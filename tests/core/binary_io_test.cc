#include "lib/core/binary_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace ecodrive::binary_io {
namespace {

struct Pod {
  std::int32_t a;
  double b;
};

std::uint64_t Bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

template <class T>
std::string Raw(const T& v) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  return s;
}

double FromBits(std::uint64_t b) {
  double x = 0;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

/// One record of every kind; ReadRecord must consume it exactly.
std::string WriteRecord() {
  std::ostringstream os;
  WriteTag(os, "record");
  Write<std::int32_t>(os, -7);
  Write<std::uint64_t>(os, 0xfedcba9876543210ULL);
  Write<double>(os, FromBits(0x7ff8dead0000beefULL));  // a NaN with a payload
  WriteVector(os, std::vector<double>{1.5, -0.0, 1e300});
  WriteVector(os, std::vector<Pod>{{1, 2.5}, {-3, 4.25}});
  WriteString(os, std::string("a\0b", 3));
  std::mt19937_64 rng(42);
  rng.discard(5);
  WriteEngine(os, rng);
  const float floats[3] = {0.25f, -1.0f, 3.0f};
  WriteArray(os, floats, 3);
  WriteTag(os, "end");
  return os.str();
}

void ReadRecord(std::istream& is) {
  ExpectTag(is, "record");
  EXPECT_EQ(Read<std::int32_t>(is, "i32"), -7);
  EXPECT_EQ(Read<std::uint64_t>(is, "u64"), 0xfedcba9876543210ULL);
  EXPECT_EQ(Bits(Read<double>(is, "nan")), 0x7ff8dead0000beefULL);
  const auto d = ReadVector<double>(is, "doubles");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], 1.5);
  EXPECT_EQ(Bits(d[1]), Bits(-0.0));
  EXPECT_EQ(d[2], 1e300);
  std::vector<Pod> pods;
  ReadVector(is, &pods, "pods");
  ASSERT_EQ(pods.size(), 2u);
  EXPECT_EQ(pods[1].a, -3);
  EXPECT_EQ(pods[1].b, 4.25);
  EXPECT_EQ(ReadString(is, "string"), std::string("a\0b", 3));
  std::mt19937_64 rng;
  ReadEngine(is, &rng, "rng");
  std::mt19937_64 expected(42);
  expected.discard(5);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(rng(), expected()) << "draw " << i;
  float floats[3] = {};
  ReadArray(is, floats, 3, "floats");
  EXPECT_EQ(floats[0], 0.25f);
  EXPECT_EQ(floats[2], 3.0f);
  ExpectTag(is, "end");
}

TEST(BinaryIo, RoundTripIsExact) {
  const std::string bytes = WriteRecord();
  std::istringstream is(bytes);
  ReadRecord(is);
  EXPECT_TRUE(AtEnd(is));
}

TEST(BinaryIo, LayoutIsRawNativeBytes) {
  std::ostringstream os;
  Write<std::uint32_t>(os, 0x01020304u);
  WriteString(os, "xy");
  WriteVector(os, std::vector<std::uint16_t>{5});
  const std::string expected = Raw(std::uint32_t{0x01020304u}) + Raw(std::uint64_t{2}) + "xy" +
                               Raw(std::uint64_t{1}) + Raw(std::uint16_t{5});
  EXPECT_EQ(os.str(), expected);
}

TEST(BinaryIo, EmptyVectorAndString) {
  std::ostringstream os;
  WriteVector(os, std::vector<double>{});
  WriteString(os, "");
  std::istringstream is(os.str());
  EXPECT_TRUE(ReadVector<double>(is, "v").empty());
  EXPECT_TRUE(ReadString(is, "s").empty());
  EXPECT_TRUE(AtEnd(is));
}

TEST(BinaryIo, TruncationAtEveryByteThrows) {
  const std::string bytes = WriteRecord();
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    std::istringstream is(bytes.substr(0, cut));
    EXPECT_THROW(ReadRecord(is), SerializationError) << "cut at " << cut;
  }
}

TEST(BinaryIo, MessageNamesWhatWasRead) {
  std::istringstream is(std::string(3, '\0'));
  try {
    Read<std::uint64_t>(is, "replay size");
    FAIL() << "no throw";
  } catch (const SerializationError& e) {
    EXPECT_NE(std::string(e.what()).find("replay size: data ends early"), std::string::npos) << e.what();
  }
}

TEST(BinaryIo, ImplausibleCountThrows) {
  std::ostringstream os;
  WriteVector(os, std::vector<double>(10, 1.0));
  {
    std::istringstream is(os.str());
    EXPECT_THROW(ReadVector<double>(is, "v", 9), SerializationError);
  }
  {
    std::istringstream is(os.str());
    EXPECT_EQ(ReadVector<double>(is, "v", 10).size(), 10u);
  }
  // A huge stored count: refused by the guard, before any allocation.
  std::ostringstream huge;
  Write<std::uint64_t>(huge, std::numeric_limits<std::uint64_t>::max());
  std::istringstream a(huge.str()), b(huge.str());
  EXPECT_THROW(ReadVector<double>(a, "v"), SerializationError);
  EXPECT_THROW(ReadString(b, "s"), SerializationError);
  // Below the guard but beyond the data: the data ends early (memory stays bounded).
  std::ostringstream big;
  Write<std::uint64_t>(big, std::uint64_t{1} << 31);
  Write<double>(big, 1.0);
  std::istringstream c(big.str()), d(big.str());
  EXPECT_THROW(ReadVector<double>(c, "v"), SerializationError);
  EXPECT_THROW(ReadString(d, "s", 100), SerializationError);
}

TEST(BinaryIo, ArrayCountMismatchThrows) {
  std::ostringstream os;
  const float f[2] = {1.0f, 2.0f};
  WriteArray(os, f, 2);
  std::istringstream is(os.str());
  float g[3] = {};
  EXPECT_THROW(ReadArray(is, g, 3, "floats"), SerializationError);
}

TEST(BinaryIo, WrongTagThrowsNamingBoth) {
  std::ostringstream os;
  WriteTag(os, "adam");
  std::istringstream is(os.str());
  try {
    ExpectTag(is, "replay");
    FAIL() << "no throw";
  } catch (const SerializationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'replay'"), std::string::npos) << m;
    EXPECT_NE(m.find("'adam'"), std::string::npos) << m;
  }
}

TEST(BinaryIo, CorruptEngineThrowsAndLeavesEngine) {
  std::ostringstream os;
  WriteString(os, "not an engine");
  std::istringstream is(os.str());
  std::mt19937_64 rng(7), copy(7);
  EXPECT_THROW(ReadEngine(is, &rng, "rng"), SerializationError);
  EXPECT_EQ(rng, copy);
}

TEST(BinaryIo, FailedWriteThrows) {
  std::ostringstream os;
  os.setstate(std::ios::badbit);
  EXPECT_THROW(Write<int>(os, 1), SerializationError);
  EXPECT_THROW(WriteString(os, "x"), SerializationError);
}

}  // namespace
}  // namespace ecodrive::binary_io
