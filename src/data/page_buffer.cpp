#include "seqsync/data/page_buffer.hpp"

#include <sys/mman.h>

#include <array>
#include <cstdint>
#include <mutex>
#include <new>
#include <utility>

namespace seqsync {
namespace {

// The size of a transparent huge page on x86-64 and arm64 (4 KiB base pages). Buffers of at least
// this size are whole huge pages, aligned to them.
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kBasePage = std::size_t{4} << 10;

struct Mapping {
  void* mapping = nullptr;
  std::size_t mapped = 0;
  void* data = nullptr;
  std::size_t size = 0;
};

// Released mappings, for reuse; never unmapped before the process ends (they are at most
// kSparePageBuffers x kMaxSparePageBufferBytes).
struct Spares {
  std::mutex mutex;
  std::array<Mapping, kSparePageBuffers> kept{};
  int count = 0;
};

Spares& spares() {
  static Spares* s = new Spares;  // never destroyed: buffers may be released during exit
  return *s;
}

std::size_t round_up(std::size_t bytes, std::size_t unit) { return (bytes + unit - 1) / unit * unit; }

}  // namespace

PageBuffer::PageBuffer(std::size_t bytes) {
  if (bytes == 0) return;
  if (bytes > SIZE_MAX - 2 * kHugePage) throw std::bad_alloc();
  const bool huge = bytes >= kHugePage;
  const std::size_t usable = round_up(bytes, huge ? kHugePage : kBasePage);
  {
    // The smallest spare that fits and is not more than twice as large.
    Spares& s = spares();
    std::lock_guard<std::mutex> lock(s.mutex);
    int best = -1;
    for (int i = 0; i < s.count; ++i) {
      const Mapping& m = s.kept[static_cast<std::size_t>(i)];
      if (m.size >= usable && m.size / 2 <= usable &&
          (best < 0 || m.size < s.kept[static_cast<std::size_t>(best)].size))
        best = i;
    }
    if (best >= 0) {
      const Mapping m = s.kept[static_cast<std::size_t>(best)];
      s.kept[static_cast<std::size_t>(best)] = s.kept[static_cast<std::size_t>(--s.count)];
      mapping_ = m.mapping;
      mapped_ = m.mapped;
      data_ = m.data;
      size_ = m.size;
      return;
    }
  }
  const std::size_t slack = huge ? kHugePage : 0;
  void* mapping = ::mmap(nullptr, usable + slack, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapping == MAP_FAILED) throw std::bad_alloc();
  auto address = reinterpret_cast<std::uintptr_t>(mapping);
  if (huge) {
    address = round_up(address, kHugePage);
    // A hint: without transparent huge pages (policy "never", other kernels) the buffer is made
    // of base pages.
    ::madvise(reinterpret_cast<void*>(address), usable, MADV_HUGEPAGE);
  }
  mapping_ = mapping;
  mapped_ = usable + slack;
  data_ = reinterpret_cast<void*>(address);
  size_ = usable;
}

void PageBuffer::release() noexcept {
  if (mapping_ == nullptr) return;
  if (size_ <= kMaxSparePageBufferBytes) {
    Spares& s = spares();
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.count < kSparePageBuffers) {
      s.kept[static_cast<std::size_t>(s.count++)] = Mapping{mapping_, mapped_, data_, size_};
      mapping_ = nullptr;
      return;
    }
  }
  ::munmap(mapping_, mapped_);
  mapping_ = nullptr;
}

int PageBuffer::spare_count() {
  Spares& s = spares();
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.count;
}

PageBuffer::~PageBuffer() { release(); }

PageBuffer::PageBuffer(PageBuffer&& other) noexcept
    : mapping_(std::exchange(other.mapping_, nullptr)),
      mapped_(std::exchange(other.mapped_, 0)),
      data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)) {}

PageBuffer& PageBuffer::operator=(PageBuffer&& other) noexcept {
  if (this != &other) {
    release();
    mapping_ = std::exchange(other.mapping_, nullptr);
    mapped_ = std::exchange(other.mapped_, 0);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

}  // namespace seqsync
