// valid_enums: a value no enumerator names (one past the last, negative, INT32_MAX) in any
// enumeration field of any message is caught; every named value passes.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

#include "hdrive/signals/valid_enums.h"

namespace hdrive::signals {
namespace {

/// Sets the `index`-th enumeration field of msg to the wire value v; returns its name ("" past
/// the last) and, in `count`, how many enumerators its type has.
template <typename T>
std::string set_enum(T& msg, int index, std::int32_t v, std::size_t& count) {
  std::string name;
  int i = 0;
  Reflect<T>::visit(msg, [&](const char* n, const char*, const char*, auto& field) {
    using F = std::remove_cvref_t<decltype(field)>;
    if constexpr (std::is_enum_v<F>) {
      if (i++ == index) {
        field = static_cast<F>(v);
        name = n;
        count = EnumNames<F>::names.size();
      }
    }
  });
  return name;
}

TEST(ValidEnums, EveryEnumerationFieldOfEveryMessageIsChecked) {
  int fields = 0;
  for_each_message([&]<typename T>() {
    EXPECT_TRUE(valid_enums(T{})) << Reflect<T>::idl;
    for (int i = 0;; ++i) {
      T probe{};
      std::size_t count = 0;
      const std::string name = set_enum(probe, i, 0, count);
      if (name.empty()) break;
      ++fields;
      for (std::int32_t v = 0; v < static_cast<std::int32_t>(count); ++v) {
        T msg{};
        set_enum(msg, i, v, count);
        EXPECT_TRUE(valid_enums(msg)) << Reflect<T>::idl << "." << name << " = " << v;
      }
      for (std::int32_t bad : {static_cast<std::int32_t>(count), 7, -1, std::numeric_limits<std::int32_t>::max(),
                               std::numeric_limits<std::int32_t>::min()}) {
        if (bad >= 0 && bad < static_cast<std::int32_t>(count)) continue;
        T msg{};
        set_enum(msg, i, bad, count);
        EXPECT_FALSE(valid_enums(msg)) << Reflect<T>::idl << "." << name << " = " << bad;
      }
    }
  });
  // idl/hdrive.idl: MeasuredState.source, SupervisorTelemetry.state, Telemetry.source and .state,
  // PlantSelection.source, ServiceStatus.lifecycle, OperatorCommand.kind, CommandAck.state,
  // ParameterRequest.op, Event.severity.
  EXPECT_EQ(fields, 10);
}

TEST(ValidEnums, NameOfAnOutOfRangeValueIsUnknown) {
  EXPECT_FALSE(in_range(static_cast<PlantSource>(3)));
  EXPECT_TRUE(in_range(PlantSource::hardware));
  EXPECT_STREQ(name_of(static_cast<SupervisorState>(7)), "unknown");
  EXPECT_STREQ(name_of(static_cast<Lifecycle>(std::numeric_limits<std::int32_t>::min())), "unknown");
  EXPECT_STREQ(name_of(static_cast<Severity>(std::numeric_limits<std::int32_t>::max())), "unknown");
}

}  // namespace
}  // namespace hdrive::signals
