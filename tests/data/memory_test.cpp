// Memory estimates and the --max-memory sizes: hand-worked values.
#include "seqsync/data/memory.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

TEST(MemoryTest, SizesReadAsUsersWriteThem) {
  std::uint64_t b = 0;
  ASSERT_TRUE(parse_memory_size("4G", b));
  EXPECT_EQ(b, 4ull << 30);
  ASSERT_TRUE(parse_memory_size("512M", b));
  EXPECT_EQ(b, 512ull << 20);
  ASSERT_TRUE(parse_memory_size("1.5GiB", b));
  EXPECT_EQ(b, 3ull << 29);
  ASSERT_TRUE(parse_memory_size("64kb", b));
  EXPECT_EQ(b, 65536u);
  ASSERT_TRUE(parse_memory_size("1000", b));
  EXPECT_EQ(b, 1000u);
  ASSERT_TRUE(parse_memory_size("2T", b));
  EXPECT_EQ(b, 2ull << 40);
  for (const char* bad : {"", "G", "-1G", "0", "4X", "4GG", "lots", "nan", "1e30", " 4G", "4 G"})
    EXPECT_FALSE(parse_memory_size(bad, b)) << bad;
}

TEST(MemoryTest, TextOfSizes) {
  EXPECT_EQ(memory_text(900), "900 bytes");
  EXPECT_EQ(memory_text(1024), "1.0 KiB");
  EXPECT_EQ(memory_text(100ull << 20), "100 MiB");
  EXPECT_EQ(memory_text(kDefaultMaxMemoryBytes), "4.0 GiB");
}

TEST(MemoryTest, RecordingBytesAreDemosTimesSamplesTimesColumns) {
  // 10 demonstrations of 2 s at 50 Hz: 101 samples each, 14 columns of 32 bytes.
  EXPECT_EQ(recording_bytes(10, 50, 2, 14), 10u * 101u * 14u * 32u);
  // Beyond 64 bits: saturated, never wrapped to a small number.
  EXPECT_EQ(recording_bytes(1e10, 1e10, 1e10, 1e3), std::numeric_limits<std::uint64_t>::max());
}

TEST(MemoryTest, CheckNamesTheEstimateTheCapAndTheAdvice) {
  EXPECT_NO_THROW(check_memory(100, 100, "x", "y", "z"));
  try {
    check_memory(5ull << 30, 4ull << 30, "generate", "--demos x --rate", "lower --demos");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "generate needs about 5.0 GiB (--demos x --rate), more than the --max-memory of 4.0 GiB: lower --demos, "
              "or raise --max-memory (docs/formats.md, \"Limits\")");
  }
}

}  // namespace
}  // namespace seqsync
