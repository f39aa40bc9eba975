// Field-by-field bit patterns of a message (Reflect<T>::visit), so two messages can be compared
// for bit-identity without reading struct padding, and NaNs compare by their bits.
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "hdrive/signals/reflect.h"

namespace hdrive::test {

struct FieldBits {
  std::string name;
  std::uint64_t bits = 0;
  bool operator==(const FieldBits&) const = default;
};

template <typename T>
std::vector<FieldBits> message_bits(const T& msg) {
  std::vector<FieldBits> out;
  signals::Reflect<T>::visit(msg, [&](const char* name, const char*, const char*, const auto& f) {
    using Field = std::remove_cvref_t<decltype(f)>;
    std::uint64_t bits = 0;
    if constexpr (std::is_same_v<Field, double>) {
      bits = std::bit_cast<std::uint64_t>(f);
    } else if constexpr (std::is_enum_v<Field>) {
      bits = static_cast<std::uint64_t>(static_cast<std::underlying_type_t<Field>>(f));
    } else if constexpr (std::is_integral_v<Field>) {
      bits = static_cast<std::uint64_t>(f);
    } else {
      bits = std::hash<std::string_view>{}(f.view());
    }
    out.push_back({name, bits});
  });
  return out;
}

}  // namespace hdrive::test
