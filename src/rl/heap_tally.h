// Counting heap blocks for the learners' memory_bound() functions (memory_bound.cpp,
// kernel_memory_bound.cpp).
#pragma once

#include <cstddef>

#include "fido/scalar.h"

namespace fido {

// Every heap block costs its bytes plus the allocator's bookkeeping and rounding. 32 bytes covers
// glibc (8-byte header, 16-byte granules), newlib-nano (8-byte header and alignment, 8-byte
// granules) and Eigen's hand-made aligned malloc (up to 16 bytes of offset when the system malloc
// is less aligned than Eigen wants).
inline constexpr std::size_t kBlockOverhead = 32;
inline constexpr std::size_t kMappedBlockBytes = 128 * 1024;  // glibc's default mmap threshold
inline constexpr std::size_t kPageBytes = 4096;

class HeapTally {
 public:
  void block(std::size_t bytes) {
    if (bytes > 0) total_ += bytes + kBlockOverhead;
  }
  void scalars(std::size_t count) { block(count * sizeof(Scalar)); }
  // A block of doubles on a host, where a large block is mapped from the system: glibc serves
  // blocks of kMappedBlockBytes or more by mmap, in whole pages.
  void doubles(std::size_t count) {
    const std::size_t bytes = count * sizeof(double);
    if (bytes >= kMappedBlockBytes) {
      total_ += (bytes + kBlockOverhead + kPageBytes - 1) / kPageBytes * kPageBytes;
    } else {
      block(bytes);
    }
  }
  std::size_t total() const { return total_; }

 private:
  std::size_t total_ = 0;
};

}  // namespace fido
