// Adapters between the middleware-free messages (hdrive/signals) and the transport's wire types
// (the idlc C structs hdrive_msg_*). Field-by-field copies generated from the one field list per
// message, so a field added to the IDL and the list is carried without touching this file.
#pragma once

#include <cstring>
#include <string_view>
#include <type_traits>

#include "hdrive/signals/messages.h"
#include "hdrive/transport/messages.h"

namespace hdrive::service {

/// The transport's message type of signals type T (WireType<signals::MeasuredState>::type is
/// hdrive_msg_MeasuredState).
template <typename T>
struct WireType;
#define HDRIVE_WIRE_TYPE(Name, LIST, idl_name, topic) \
  template <>                                         \
  struct WireType<signals::Name> {                    \
    using type = hdrive_msg_##Name;                   \
  };
HDRIVE_MESSAGES(HDRIVE_WIRE_TYPE)
#undef HDRIVE_WIRE_TYPE

template <typename T>
using Wire = typename WireType<T>::type;

namespace detail {

template <typename Dst, typename Src>
void assign(Dst& dst, const Src& src) {
  if constexpr (std::is_enum_v<Dst> || std::is_enum_v<Src>) {
    dst = static_cast<Dst>(src);
  } else {
    dst = src;
  }
}

template <std::size_t N, std::size_t M>
void assign(char (&dst)[N], const signals::Text<M>& src) {
  const std::string_view v = src.view();
  const std::size_t n = v.size() < N - 1 ? v.size() : N - 1;
  std::memcpy(dst, v.data(), n);
  dst[n] = '\0';
}

template <std::size_t M, std::size_t N>
void assign(signals::Text<M>& dst, const char (&src)[N]) {
  dst.assign(std::string_view(src, strnlen(src, N)));
}

}  // namespace detail

#define HDRIVE_TO_WIRE_FIELD(type, name, unit, description) detail::assign(w.name, s.name);
#define HDRIVE_FROM_WIRE_FIELD(type, name, unit, description) detail::assign(s.name, w.name);
#define HDRIVE_WIRE_CONVERT(Name, LIST, idl_name, topic)                              \
  inline void to_wire(const signals::Name& s, hdrive_msg_##Name& w) { LIST(HDRIVE_TO_WIRE_FIELD) } \
  inline void from_wire(const hdrive_msg_##Name& w, signals::Name& s) { LIST(HDRIVE_FROM_WIRE_FIELD) }
HDRIVE_MESSAGES(HDRIVE_WIRE_CONVERT)
#undef HDRIVE_WIRE_CONVERT
#undef HDRIVE_TO_WIRE_FIELD
#undef HDRIVE_FROM_WIRE_FIELD

}  // namespace hdrive::service
