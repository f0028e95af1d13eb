// PageBuffer: at least the bytes asked for, writable and zero when fresh; released buffers are
// kept (a bounded number) and handed to the next request that fits; moves transfer ownership.
#include "seqsync/data/page_buffer.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace seqsync {
namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;

TEST(PageBuffer, EmptyHoldsNothing) {
  PageBuffer none(0);
  EXPECT_EQ(none.data(), nullptr);
  EXPECT_EQ(none.size(), 0u);
}

TEST(PageBuffer, FreshMemoryIsZeroWritableAndAligned) {
  // Each request larger than any buffer released before it: fresh pages every time.
  for (std::size_t bytes : {std::size_t{1}, 3 * kMiB + 17, 9 * kMiB}) {
    PageBuffer b(bytes);
    ASSERT_NE(b.data(), nullptr);
    EXPECT_GE(b.size(), bytes);
    const auto* p = static_cast<const unsigned char*>(b.data());
    bool zero = true;
    for (std::size_t i = 0; i < b.size(); i += 4093) zero = zero && p[i] == 0;
    EXPECT_TRUE(zero) << bytes;
    std::memset(b.data(), 0xab, b.size());
    EXPECT_EQ(static_cast<const unsigned char*>(b.data())[b.size() - 1], 0xab);
    // Buffers of a huge page or more start on one, so each whole huge page can be one.
    if (bytes >= 2 * kMiB) {
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.data()) % (2 * kMiB), 0u) << bytes;
    }
  }
}

TEST(PageBuffer, AReleasedBufferServesTheNextThatFits) {
  void* first = nullptr;
  {
    PageBuffer a(20 * kMiB);
    first = a.data();
    static_cast<char*>(a.data())[0] = 42;
  }
  EXPECT_GE(PageBuffer::spare_count(), 1);
  PageBuffer b(19 * kMiB);  // fits the 20 MiB one, not more than twice smaller
  EXPECT_EQ(b.data(), first);
  EXPECT_EQ(static_cast<char*>(b.data())[0], 42) << "a reused buffer keeps its contents (unspecified)";
  PageBuffer c(5 * kMiB);  // would waste most of a 20 MiB spare: fresh pages
  EXPECT_NE(c.data(), first);
}

TEST(PageBuffer, AtMostTheBoundedNumberOfSparesIsKept) {
  {
    std::vector<PageBuffer> many;
    for (int i = 0; i < kSparePageBuffers + 3; ++i) many.emplace_back(3 * kMiB);
  }
  EXPECT_LE(PageBuffer::spare_count(), kSparePageBuffers);
  { PageBuffer large(kMaxSparePageBufferBytes + kMiB); }  // too large to keep
  EXPECT_LE(PageBuffer::spare_count(), kSparePageBuffers);
}

TEST(PageBuffer, MovesTransferTheMemory) {
  PageBuffer a(kMiB);
  void* p = a.data();
  PageBuffer b(std::move(a));
  EXPECT_EQ(b.data(), p);
  EXPECT_EQ(a.data(), nullptr);  // NOLINT(bugprone-use-after-move): moved-from is empty
  PageBuffer c;
  c = std::move(b);
  EXPECT_EQ(c.data(), p);
  EXPECT_EQ(b.size(), 0u);  // NOLINT(bugprone-use-after-move)
}

}  // namespace
}  // namespace seqsync
