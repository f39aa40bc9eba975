// Compile-time field lists of the messages: Reflect<T>::visit(msg, f) calls
// f(name, unit, description, field) for each field in IDL order. Everything that walks a message
// generically (log rows, vendor adapters, text echo) is built on this one mechanism.
#pragma once

#include <cmath>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "hdrive/signals/messages.h"

namespace hdrive::signals {

template <typename T>
struct Reflect;

#define HDRIVE_VISIT_FIELD(type, name, unit, description) f(#name, unit, description, msg.name);

#define HDRIVE_DECLARE_REFLECT(Name, LIST, idl_name, topic_name)        \
  template <>                                                           \
  struct Reflect<Name> {                                                \
    static constexpr std::string_view idl = idl_name;                   \
    static constexpr std::string_view topic = topic_name;               \
    template <typename M, typename F>                                   \
    static void visit(M& msg, F&& f) {                                  \
      LIST(HDRIVE_VISIT_FIELD)                                          \
    }                                                                   \
  };
HDRIVE_MESSAGES(HDRIVE_DECLARE_REFLECT)
#undef HDRIVE_DECLARE_REFLECT

/// Calls f.template operator()<T>() for every message type, in IDL order.
template <typename F>
void for_each_message(F&& f) {
#define HDRIVE_CALL(Name, LIST, idl_name, topic) f.template operator()<Name>();
  HDRIVE_MESSAGES(HDRIVE_CALL)
#undef HDRIVE_CALL
}

/// True when the topic table (idl/topics.table) says the logger records every sample of T.
template <typename T>
inline constexpr bool is_logged = false;
#define HDRIVE_LOGGED(Name, topic, profile, logged, writers, rate, readers, doc) \
  template <>                                                                      \
  inline constexpr bool is_logged<Name> = logged;
HDRIVE_TOPICS(HDRIVE_LOGGED)
#undef HDRIVE_LOGGED

/// std::tuple of the message types the logger records (is_logged), in topic-table order.
#define HDRIVE_IF_LOGGED(Name, LIST, idl_name, topic) std::conditional_t<is_logged<Name>, std::tuple<Name>, std::tuple<>>{},
using LoggedMessages = decltype(std::tuple_cat(HDRIVE_MESSAGES(HDRIVE_IF_LOGGED) std::tuple<>{}));
#undef HDRIVE_IF_LOGGED

/// True when every floating-point field of `msg` is finite: a NaN or an infinity anywhere in a
/// sample makes it invalid (the servo and supervisor refuse such samples). Real-time safe.
template <typename T>
[[nodiscard]] bool all_finite(const T& msg) noexcept {
  bool ok = true;
  Reflect<T>::visit(msg, [&](const char*, const char*, const char*, const auto& v) {
    if constexpr (std::is_floating_point_v<std::remove_cvref_t<decltype(v)>>) ok = ok && std::isfinite(v);
  });
  return ok;
}

/// Table name of a topic in the log: the topic without its "hdrive/" prefix.
[[nodiscard]] constexpr std::string_view table_name(std::string_view topic) {
  constexpr std::string_view prefix = "hdrive/";
  return topic.substr(0, prefix.size()) == prefix ? topic.substr(prefix.size()) : topic;
}

}  // namespace hdrive::signals
