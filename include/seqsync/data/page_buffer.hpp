// Large scratch memory taken from the kernel in whole pages, for tables of megabytes that are
// filled once and read many times (the learner's kernel tables).
//
// First touching memory is what such a table costs most on a virtual machine: each 4 KiB page
// fault leaves the guest (about 10 us measured on the 2-vCPU CI machine type: 2.5 ms per
// megabyte, more than filling it). A PageBuffer asks for transparent huge pages (madvise; used
// where the kernel's policy allows, see /sys/kernel/mm/transparent_hugepage), and a released
// buffer is kept (at most kSparePageBuffers of them, each at most kMaxSparePageBufferBytes) for
// the next one that fits, so a process filling one table after another faults its pages once.
// The contents of a new buffer are unspecified: zero when fresh, a previous user's when reused.
#pragma once

#include <cstddef>

namespace seqsync {

inline constexpr int kSparePageBuffers = 4;
inline constexpr std::size_t kMaxSparePageBufferBytes = std::size_t{64} << 20;

class PageBuffer {
 public:
  PageBuffer() = default;
  // At least `bytes` of memory (none for 0); throws std::bad_alloc when the kernel refuses.
  explicit PageBuffer(std::size_t bytes);
  ~PageBuffer();
  PageBuffer(PageBuffer&& other) noexcept;
  PageBuffer& operator=(PageBuffer&& other) noexcept;
  PageBuffer(const PageBuffer&) = delete;
  PageBuffer& operator=(const PageBuffer&) = delete;

  void* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }

  // The mappings kept for reuse right now (tests).
  static int spare_count();

 private:
  void release() noexcept;
  void* mapping_ = nullptr;  // what munmap releases: the aligned buffer plus its slack
  std::size_t mapped_ = 0;
  void* data_ = nullptr;
  std::size_t size_ = 0;  // usable from data_: at least what was asked
};

}  // namespace seqsync
