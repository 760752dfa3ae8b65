#pragma once
/// The newest value of a trivially copyable T, written by one thread and read by any number of others, without a
/// lock: the writer (the 1 kHz haptic loop) never waits for a reader (the dashboard, the browser view), and a
/// reader always gets one whole value, never a mix of two writes. A sequence lock (Lamport 1977; Boehm, "Can
/// seqlocks get along with programming language memory models?", MSPC 2012): the value is kept as relaxed atomic
/// words between two stores of an even/odd sequence, so there is no data race in the C++ memory model.
/// Used by the live session's frames (live/live_frame.h) and the DDS endpoints' real-time mailboxes
/// (teleop_dds/endpoint.h). `Store` is wait-free, noexcept and allocates nothing; `Load` retries while a write is
/// in progress (bounded by the writer's rate in practice).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace nanoteleop::common {

template <typename T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue holds plain records only");
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  LatestValue() noexcept { Store(T{}); sequence_.store(0, std::memory_order_relaxed); }

  /// Publishes `value` (one writer thread only).
  void Store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t sequence = sequence_.load(std::memory_order_relaxed);
    sequence_.store(sequence + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_relaxed);
    sequence_.store(sequence + 2, std::memory_order_release);
  }

  /// The newest whole value, and in `version` how many values were stored before it was (0 before the first
  /// Store; a reader polling at its own rate sees whether anything new came).
  T Load(std::uint64_t* version = nullptr) const noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::uint64_t before = 0;
    for (;;) {
      before = sequence_.load(std::memory_order_acquire);
      if (before & 1u) continue;
      for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) == before) break;
    }
    T value;
    std::memcpy(static_cast<void*>(&value), words.data(), sizeof(T));
    if (version != nullptr) *version = before / 2;
    return value;
  }

 private:
  std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace nanoteleop::common
