// Fixed-capacity text for message fields that the IDL declares as string<N> (N+1 bytes with the
// terminating zero, like idlc's char[N+1]). No allocation, so messages stay trivially copyable.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace hdrive::signals {

template <std::size_t Capacity>
struct Text {
  std::array<char, Capacity + 1> chars{};

  /// Copies `s`, truncated to Capacity characters.
  void assign(std::string_view s) {
    const std::size_t n = std::min(s.size(), Capacity);
    std::copy_n(s.data(), n, chars.data());
    chars[n] = '\0';
  }
  [[nodiscard]] std::string_view view() const { return std::string_view(chars.data()); }
  friend bool operator==(const Text& a, const Text& b) { return a.view() == b.view(); }
};

template <typename>
inline constexpr bool is_text_v = false;
template <std::size_t N>
inline constexpr bool is_text_v<Text<N>> = true;

using Text31 = Text<31>;
using Text127 = Text<127>;
using Text255 = Text<255>;

}  // namespace hdrive::signals
