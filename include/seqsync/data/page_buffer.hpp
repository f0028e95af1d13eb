// Large scratch memory taken from the kernel in whole pages, for tables of megabytes that are
// filled once and read many times (the learner's kernel tables).
//
// Memory from malloc of that size is a fresh mapping too, but is first cleared by the library and
// then faulted in one 4 KiB page at a time: on a virtual machine a fault costs microseconds, and a
// 9 MB table thousands of them. A PageBuffer asks for transparent huge pages (madvise; used where
// the kernel's policy allows, see /sys/kernel/mm/transparent_hugepage) and relies on the kernel's
// zero fill instead of clearing: a few faults per table. Everything reads as zero until written.
#pragma once

#include <cstddef>

namespace seqsync {

class PageBuffer {
 public:
  PageBuffer() = default;
  // At least `bytes` of zeroed memory (none for 0); throws std::bad_alloc when the kernel refuses.
  explicit PageBuffer(std::size_t bytes);
  ~PageBuffer();
  PageBuffer(PageBuffer&& other) noexcept;
  PageBuffer& operator=(PageBuffer&& other) noexcept;
  PageBuffer(const PageBuffer&) = delete;
  PageBuffer& operator=(const PageBuffer&) = delete;

  void* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }

 private:
  void* mapping_ = nullptr;  // what munmap releases: the aligned buffer plus its slack
  std::size_t mapped_ = 0;
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace seqsync
