// Byte order of stored samples, and in-place swapping.
#include "core/byte_order.h"

#include <algorithm>
#include <cstring>

namespace siv {

std::string_view to_string(ByteOrder order) { return order == ByteOrder::Little ? "little" : "big"; }

namespace {
inline std::uint16_t byteswap_word(std::uint16_t v) { return __builtin_bswap16(v); }
inline std::uint32_t byteswap_word(std::uint32_t v) { return __builtin_bswap32(v); }
inline std::uint64_t byteswap_word(std::uint64_t v) { return __builtin_bswap64(v); }

template <class U>
void swap_words(std::span<std::byte> bytes) {
  const std::size_t n = bytes.size() / sizeof(U);
  std::byte* p = bytes.data();
  for (std::size_t i = 0; i < n; ++i, p += sizeof(U)) {
    U v;
    std::memcpy(&v, p, sizeof(U));
    v = byteswap_word(v);
    std::memcpy(p, &v, sizeof(U));
  }
}
}  // namespace

void swap_bytes_inplace(std::span<std::byte> bytes, std::size_t sample_size) {
  switch (sample_size) {
    case 1: return;
    case 2: swap_words<std::uint16_t>(bytes); return;
    case 4: swap_words<std::uint32_t>(bytes); return;
    case 8: swap_words<std::uint64_t>(bytes); return;
    default:
      for (std::size_t i = 0; i + sample_size <= bytes.size(); i += sample_size)
        std::reverse(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                     bytes.begin() + static_cast<std::ptrdiff_t>(i + sample_size));
  }
}

}  // namespace siv
