#pragma once
/// A fixed-capacity single-producer single-consumer queue of plain records (Lamport's ring, with C++ acquire/release
/// atomics on the two indices): one thread pushes, one other thread pops, neither ever takes a lock or waits. The
/// haptic loop uses it both ways round (docs/live.md): the UI thread pushes key commands the loop pops
/// (live/live_input.h), the loop pushes each tick's sample the recorder's writer thread pops
/// (live/session_recorder.h). Storage is allocated once, at construction; a full ring refuses the push and counts
/// it (`dropped`), it never grows. Push and Pop are noexcept and allocate nothing.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace nanoteleop::live {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing holds plain records only");

 public:
  /// `capacity` records (> 0).
  explicit SpscRing(std::size_t capacity) : slots_(capacity > 0 ? capacity : 1) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer: false (and counted in dropped()) when full.
  bool Push(const T& value) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= slots_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[tail % slots_.size()] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  /// Consumer: the oldest record, false when empty.
  bool Pop(T* value) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    *value = slots_[head % slots_.size()];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  std::size_t capacity() const noexcept { return slots_.size(); }
  /// Pushes refused because the ring was full.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<T> slots_;
  std::atomic<std::uint64_t> head_{0};
  std::atomic<std::uint64_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace nanoteleop::live
