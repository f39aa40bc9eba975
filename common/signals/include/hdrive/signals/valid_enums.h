// valid_enums(msg): every enumeration field of a message holds a value the IDL names. A foreign
// writer can put any 32-bit value in an enum's place (XCDR1 carries it as an int32; Fast DDS
// delivers it unchecked, docs/safety.md "Out-of-range enumeration values"): a receiver that acts on
// such a sample refuses it, the way it refuses a non-finite one (signals::all_finite).
#pragma once

#include <type_traits>

#include "hdrive/signals/enums.h"
#include "hdrive/signals/reflect.h"

namespace hdrive::signals {

/// True when every enumeration field of `msg` is in range. Real-time safe.
template <typename T>
[[nodiscard]] bool valid_enums(const T& msg) noexcept {
  bool ok = true;
  Reflect<T>::visit(msg, [&](const char*, const char*, const char*, const auto& v) {
    if constexpr (std::is_enum_v<std::remove_cvref_t<decltype(v)>>) ok = ok && in_range(v);
  });
  return ok;
}

}  // namespace hdrive::signals
