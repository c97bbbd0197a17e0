// SPDX-License-Identifier: GPL-3.0-or-later
#include "process_memory.h"

#include <malloc.h>
#include <sys/resource.h>

#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/core/core_c.h>  // CV_AUTOSTEP

#include "core/huge_pages.h"

namespace hullmap::cli {
namespace {

// OpenCV's images from huge pages from 2 MB on, the rest as OpenCV's own
// allocator gives them (cv::fastMalloc). The allocator's contract
// (cv::MatAllocator, opencv2/core/mat.hpp): fill in the steps of a dense
// array where the caller gave none, and own the memory unless the caller
// gave its own.
class HugePageImageAllocator final : public cv::MatAllocator {
 public:
  static constexpr size_t kLargeBytes = size_t{2} << 20;

  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag,
                         cv::UMatUsageFlags) const override {
    size_t bytes = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (data && step[i] != CV_AUTOSTEP) {
          CV_Assert(bytes <= step[i]);
          bytes = step[i];
        } else {
          step[i] = bytes;
        }
      }
      bytes *= static_cast<size_t>(sizes[i]);
    }
    auto* u = new cv::UMatData(this);
    u->size = bytes;
    if (data) {
      u->data = u->origdata = static_cast<uchar*>(data);
      u->flags |= cv::UMatData::USER_ALLOCATED;
    } else if (bytes >= kLargeBytes) {
      u->data = u->origdata = static_cast<uchar*>(allocateOnHugePages(bytes));
    } else {
      u->data = u->origdata = static_cast<uchar*>(cv::fastMalloc(bytes));
    }
    return u;
  }

  bool allocate(cv::UMatData*, cv::AccessFlag, cv::UMatUsageFlags) const override { return false; }

  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    CV_Assert(u->urefcount == 0 && u->refcount == 0);
    if (!(u->flags & cv::UMatData::USER_ALLOCATED)) {
      if (u->size >= kLargeBytes) {
        std::free(u->origdata);
      } else {
        cv::fastFree(u->origdata);
      }
    }
    delete u;
  }
};

}  // namespace

void prepareProcessMemory() {
  // Chunks up to 32 MB (glibc's largest threshold) from the heap, and a
  // heap that keeps up to 1 GiB free rather than shrinking: an image freed
  // is the next one's memory, its pages already faulted in.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Never destroyed: images freed while the program exits (OpenCV's own
  // static ones among them) still need it.
  static HugePageImageAllocator* const allocator = new HugePageImageAllocator;
  cv::Mat::setDefaultAllocator(allocator);
}

double peakResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024;  // kB on Linux
}

}  // namespace hullmap::cli
