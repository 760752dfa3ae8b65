#pragma once
/// Bounds-checked reading of fixed-width integers and IEEE-754 floats of either byte order from a byte buffer,
/// for the binary AFM formats (JPK channel data are big-endian, Igor binary waves are either).
/// Out-of-range reads throw std::out_of_range, a std::logic_error: readers check the sizes first (and throw
/// AfmDataError naming the file), so one reaching a user is a bug.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace nanoteleop::identification {

enum class ByteOrder { kLittle, kBig };

/// The unsigned integer of `sizeof(T)` bytes at `data`, in `order`. No bounds check (callers check).
template <typename UInt>
UInt LoadUnsigned(const unsigned char* data, ByteOrder order) noexcept {
  UInt value = 0;
  if (order == ByteOrder::kBig) {
    for (std::size_t i = 0; i < sizeof(UInt); ++i) value = static_cast<UInt>((value << 8) | data[i]);
  } else {
    for (std::size_t i = sizeof(UInt); i-- > 0;) value = static_cast<UInt>((value << 8) | data[i]);
  }
  return value;
}

/// A value of arithmetic type T (int8..int64, uint8..uint64, float, double) stored at `data` in `order`.
template <typename T>
T LoadValue(const unsigned char* data, ByteOrder order) noexcept {
  static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);
  using UInt = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  return std::bit_cast<T>(LoadUnsigned<UInt>(data, order));
}

/// `count` values of type T stored back to back at `data` in `order`, converted to double into `out`. No bounds
/// check (callers check). In the machine's own byte order this is a plain vectorisable copy-and-convert.
template <typename T>
void LoadValuesAsDouble(const unsigned char* data, std::size_t count, ByteOrder order, double* out) noexcept {
  const bool native = (order == ByteOrder::kLittle) == (std::endian::native == std::endian::little);
  if (native) {
    for (std::size_t i = 0; i < count; ++i) {
      T value;
      std::memcpy(&value, data + i * sizeof(T), sizeof(T));
      out[i] = static_cast<double>(value);
    }
    return;
  }
  for (std::size_t i = 0; i < count; ++i) out[i] = static_cast<double>(LoadValue<T>(data + i * sizeof(T), order));
}

/// A read cursor over a byte buffer that refuses to read past its end.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, ByteOrder order) : bytes_(bytes), order_(order) {}

  template <typename T>
  T Read() {
    Require(sizeof(T));
    const T value = LoadValue<T>(Data() + position_, order_);
    position_ += sizeof(T);
    return value;
  }
  /// `count` raw bytes as a string_view into the buffer.
  std::string_view ReadBytes(std::size_t count) {
    Require(count);
    const std::string_view result = bytes_.substr(position_, count);
    position_ += count;
    return result;
  }
  void Skip(std::size_t count) {
    Require(count);
    position_ += count;
  }
  void Seek(std::size_t position) {
    if (position > bytes_.size()) {
      throw std::out_of_range("offset " + std::to_string(position) + " is past the end (" +
                              std::to_string(bytes_.size()) + " bytes)");
    }
    position_ = position;
  }
  std::size_t position() const { return position_; }
  std::size_t remaining() const { return bytes_.size() - position_; }
  ByteOrder order() const { return order_; }
  void set_order(ByteOrder order) { order_ = order; }

 private:
  const unsigned char* Data() const { return reinterpret_cast<const unsigned char*>(bytes_.data()); }
  void Require(std::size_t count) const {
    if (count > bytes_.size() - position_) {
      throw std::out_of_range("needs " + std::to_string(count) + " bytes at offset " + std::to_string(position_) +
                              " but the data end at " + std::to_string(bytes_.size()));
    }
  }

  std::string_view bytes_;
  std::size_t position_ = 0;
  ByteOrder order_;
};

}  // namespace nanoteleop::identification
