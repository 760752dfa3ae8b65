#include "session/sample_ring_buffer.h"

#include <algorithm>

namespace nanoteleop::session {

SampleRingBuffer::SampleRingBuffer(std::size_t capacity) : buffer_(std::max<std::size_t>(capacity, 1)) {}

void SampleRingBuffer::Push(const SessionSample& sample) noexcept {
  buffer_[next_] = sample;
  next_ = next_ + 1 == buffer_.size() ? 0 : next_ + 1;
  size_ = std::min(size_ + 1, buffer_.size());
  ++total_;
}

const SessionSample& SampleRingBuffer::operator[](std::size_t i) const noexcept {
  const std::size_t oldest = size_ < buffer_.size() ? 0 : next_;
  return buffer_[(oldest + i) % buffer_.size()];
}

}  // namespace nanoteleop::session
