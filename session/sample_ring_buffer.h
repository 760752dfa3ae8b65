#pragma once
/// A fixed-capacity ring of the newest session samples, for a caller that wants the recent history of a session
/// without allocating per tick.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "session/session_sample.h"

namespace nanoteleop::session {

/// Fixed-capacity ring of the newest samples (allocated at construction; Push never allocates).
class SampleRingBuffer {
 public:
  explicit SampleRingBuffer(std::size_t capacity);
  void Push(const SessionSample& sample) noexcept;
  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return buffer_.size(); }
  std::uint64_t total_pushed() const noexcept { return total_; }
  /// i-th oldest sample still held, i < size().
  const SessionSample& operator[](std::size_t i) const noexcept;
  void Clear() noexcept { size_ = 0; next_ = 0; total_ = 0; }

 private:
  std::vector<SessionSample> buffer_;
  std::size_t next_ = 0;
  std::size_t size_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace nanoteleop::session
