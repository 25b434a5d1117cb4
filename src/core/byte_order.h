// Byte order of stored samples, and in-place swapping.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace siv {

enum class ByteOrder { Little, Big };

inline constexpr ByteOrder kHostByteOrder =
    std::endian::native == std::endian::little ? ByteOrder::Little : ByteOrder::Big;

std::string_view to_string(ByteOrder order);

// Reverses the bytes of every `sample_size`-byte sample in `bytes` (sizes 1, 2, 4, 8).
// bytes.size() must be a multiple of sample_size.
void swap_bytes_inplace(std::span<std::byte> bytes, std::size_t sample_size);

}  // namespace siv
