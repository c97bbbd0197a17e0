// SPDX-License-Identifier: GPL-3.0-or-later
// The reproducible heap, and the program's `new` and `delete` (the
// replaceable allocation functions of the C++ standard, [new.delete]),
// which hand a thread's allocations to it while one of its scopes lives
// and to malloc otherwise.
#include "core/reproducible_heap.h"

#include <sys/mman.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <stdexcept>

namespace hullmap {
namespace {

// One range of address space for every thread's heap, reserved (not
// committed: PROT_NONE) the first time a scope starts, each thread taking
// a slot of it: one range check then tells delete whose memory it frees.
constexpr std::size_t kSlotBytes = std::size_t{16} << 30;
constexpr std::size_t kSlots = 64;
constexpr std::size_t kCommitStep = std::size_t{64} << 20;
constexpr std::size_t kBlockAlignment = 16;

std::atomic<char*> reserved_space{nullptr};
std::atomic<std::size_t> slots_taken{0};

// Size classes: 16-byte steps up to 1 KB, then powers of two.
constexpr int kSmallClasses = 64;
constexpr int kClasses = kSmallClasses + 24;  // up to 2^34 bytes, a slot's 16 GB
constexpr std::uint32_t kNotReused = kClasses;  // over-aligned blocks: taken fresh, never reused

int sizeClass(std::size_t bytes) {
  if (bytes <= 1024) return bytes == 0 ? 0 : static_cast<int>((bytes - 1) / 16);
  int power = 11;  // 2048
  while ((std::size_t{1} << power) < bytes) ++power;
  return kSmallClasses + power - 11;
}
std::size_t classBytes(int size_class) {
  return size_class < kSmallClasses ? static_cast<std::size_t>(size_class + 1) * 16
                                    : std::size_t{1} << (size_class - kSmallClasses + 11);
}

// Before every block: its class, and the scope that took it (a block of an
// earlier scope of the thread, freed late, is not reused).
struct alignas(kBlockAlignment) BlockHeader {
  std::uint32_t size_class;
  std::uint32_t scope;
};
static_assert(sizeof(BlockHeader) == kBlockAlignment, "headers keep blocks 16-byte aligned");

// A thread's heap: trivially destructible and zero to begin with, so that
// `new` may use it from the first allocation of a thread, static
// constructors included.
struct ThreadHeap {
  char* base;       // the thread's slot; null until its first scope
  char* committed;  // [base, committed) readable and writable
  char* top;        // blocks are taken from here on
  void* freed[kClasses];
  std::uint32_t scope;
  bool active;
};
thread_local ThreadHeap thread_heap;

char* reservedSpace() {
  char* space = reserved_space.load(std::memory_order_acquire);
  if (space) return space;
  void* mapped = mmap(nullptr, kSlotBytes * kSlots, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (mapped == MAP_FAILED) throw std::bad_alloc();
  char* expected = nullptr;
  if (!reserved_space.compare_exchange_strong(expected, static_cast<char*>(mapped), std::memory_order_acq_rel)) {
    munmap(mapped, kSlotBytes * kSlots);  // another thread reserved it first
    return expected;
  }
  return static_cast<char*>(mapped);
}

bool inReservedSpace(const void* pointer) {
  const char* space = reserved_space.load(std::memory_order_acquire);
  const char* p = static_cast<const char*>(pointer);
  return space && p >= space && p < space + kSlotBytes * kSlots;
}

// Makes the thread's slot readable and writable up to `end`, in steps of
// kCommitStep (address space beyond the slot: bad_alloc).
void commitUpTo(ThreadHeap& heap, const char* end) {
  if (end <= heap.committed) return;
  if (end > heap.base + kSlotBytes) throw std::bad_alloc();
  const std::size_t grow = (static_cast<std::size_t>(end - heap.committed) + kCommitStep - 1) / kCommitStep * kCommitStep;
  if (mprotect(heap.committed, grow, PROT_READ | PROT_WRITE) != 0) throw std::bad_alloc();
  madvise(heap.committed, grow, MADV_HUGEPAGE);  // advice: fewer page faults for the same memory
  heap.committed += grow;
}

void* takeBlock(ThreadHeap& heap, std::size_t bytes, std::size_t alignment) {
  if (alignment <= kBlockAlignment) {
    const int size_class = sizeClass(bytes);
    if (void* reused = heap.freed[size_class]) {
      heap.freed[size_class] = *static_cast<void**>(reused);
      return reused;
    }
    char* block = heap.top + sizeof(BlockHeader);
    commitUpTo(heap, block + classBytes(size_class));
    *reinterpret_cast<BlockHeader*>(heap.top) = {static_cast<std::uint32_t>(size_class), heap.scope};
    heap.top = block + classBytes(size_class);
    return block;
  }
  const auto start = reinterpret_cast<std::uintptr_t>(heap.top + sizeof(BlockHeader));
  char* block = reinterpret_cast<char*>((start + alignment - 1) / alignment * alignment);
  const std::size_t rounded = (bytes + kBlockAlignment - 1) / kBlockAlignment * kBlockAlignment;
  commitUpTo(heap, block + rounded);
  *reinterpret_cast<BlockHeader*>(block - sizeof(BlockHeader)) = {kNotReused, heap.scope};
  heap.top = block + rounded;
  return block;
}

void returnBlock(ThreadHeap& heap, void* block) {
  const char* p = static_cast<const char*>(block);
  if (!heap.active || p < heap.base || p >= heap.top) return;  // an earlier scope's, or another thread's: left
  const BlockHeader& header = *reinterpret_cast<const BlockHeader*>(p - sizeof(BlockHeader));
  if (header.scope != heap.scope || header.size_class == kNotReused) return;
  *static_cast<void**>(block) = heap.freed[header.size_class];
  heap.freed[header.size_class] = block;
}

void* allocate(std::size_t bytes, std::size_t alignment) {
  ThreadHeap& heap = thread_heap;
  if (heap.active) return takeBlock(heap, bytes, alignment);
  for (;;) {
    void* memory = nullptr;
    if (alignment <= alignof(std::max_align_t)) {
      memory = std::malloc(bytes == 0 ? 1 : bytes);
    } else if (posix_memalign(&memory, alignment, bytes == 0 ? 1 : bytes) != 0) {
      memory = nullptr;
    }
    if (memory) return memory;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void deallocate(void* memory) noexcept {
  if (!memory) return;
  if (inReservedSpace(memory)) {
    returnBlock(thread_heap, memory);
  } else {
    std::free(memory);
  }
}

}  // namespace

ReproducibleHeapScope::ReproducibleHeapScope() {
  ThreadHeap& heap = thread_heap;
  if (heap.active) throw std::logic_error("reproducible heap scopes do not nest");
  if (!heap.base) {
    char* space = reservedSpace();
    const std::size_t slot = slots_taken.fetch_add(1);
    if (slot >= kSlots) throw std::bad_alloc();
    heap.base = heap.committed = space + slot * kSlotBytes;
  }
  heap.top = heap.base;
  for (void*& list : heap.freed) list = nullptr;
  ++heap.scope;
  heap.active = true;
}

ReproducibleHeapScope::~ReproducibleHeapScope() { thread_heap.active = false; }

ReproducibleHeapScope::Pause::Pause() : was_active_(thread_heap.active) { thread_heap.active = false; }
ReproducibleHeapScope::Pause::~Pause() { thread_heap.active = was_active_; }

std::uint64_t ReproducibleHeapScope::bytesTaken() {
  const ThreadHeap& heap = thread_heap;
  return heap.active ? static_cast<std::uint64_t>(heap.top - heap.base) : 0;
}

}  // namespace hullmap

// The replaceable allocation functions, every form of them.
void* operator new(std::size_t bytes) { return hullmap::allocate(bytes, 0); }
void* operator new[](std::size_t bytes) { return hullmap::allocate(bytes, 0); }
void* operator new(std::size_t bytes, std::align_val_t alignment) {
  return hullmap::allocate(bytes, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t bytes, std::align_val_t alignment) {
  return hullmap::allocate(bytes, static_cast<std::size_t>(alignment));
}
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
  try {
    return hullmap::allocate(bytes, 0);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept { return operator new(bytes, std::nothrow); }
void* operator new(std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return hullmap::allocate(bytes, static_cast<std::size_t>(alignment));
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return operator new(bytes, alignment, std::nothrow);
}
void operator delete(void* memory) noexcept { hullmap::deallocate(memory); }
void operator delete[](void* memory) noexcept { hullmap::deallocate(memory); }
void operator delete(void* memory, std::size_t) noexcept { hullmap::deallocate(memory); }
void operator delete[](void* memory, std::size_t) noexcept { hullmap::deallocate(memory); }
void operator delete(void* memory, std::align_val_t) noexcept { hullmap::deallocate(memory); }
void operator delete[](void* memory, std::align_val_t) noexcept { hullmap::deallocate(memory); }
void operator delete(void* memory, std::size_t, std::align_val_t) noexcept { hullmap::deallocate(memory); }
void operator delete[](void* memory, std::size_t, std::align_val_t) noexcept { hullmap::deallocate(memory); }
void operator delete(void* memory, const std::nothrow_t&) noexcept { hullmap::deallocate(memory); }
void operator delete[](void* memory, const std::nothrow_t&) noexcept { hullmap::deallocate(memory); }
void operator delete(void* memory, std::align_val_t, const std::nothrow_t&) noexcept { hullmap::deallocate(memory); }
void operator delete[](void* memory, std::align_val_t, const std::nothrow_t&) noexcept { hullmap::deallocate(memory); }
