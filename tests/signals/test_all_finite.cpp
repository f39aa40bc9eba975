// all_finite: a NaN or an infinity in any floating-point field of any message is caught.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "hdrive/signals/reflect.h"

namespace hdrive::signals {
namespace {

/// Sets the `index`-th floating-point field of msg to v; returns its name ("" past the last).
template <typename T>
std::string poison(T& msg, int index, double v) {
  std::string name;
  int i = 0;
  Reflect<T>::visit(msg, [&](const char* n, const char*, const char*, auto& field) {
    if constexpr (std::is_floating_point_v<std::remove_cvref_t<decltype(field)>>) {
      if (i++ == index) {
        field = v;
        name = n;
      }
    }
  });
  return name;
}

TEST(AllFinite, EveryFloatingPointFieldOfEveryMessageIsChecked) {
  int checked = 0;
  for_each_message([&]<typename T>() {
    EXPECT_TRUE(all_finite(T{})) << Reflect<T>::idl;
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()}) {
      for (int i = 0;; ++i) {
        T msg{};
        const std::string name = poison(msg, i, bad);
        if (name.empty()) break;
        EXPECT_FALSE(all_finite(msg)) << Reflect<T>::idl << "." << name << " = " << bad;
        ++checked;
      }
    }
  });
  // MeasuredState alone has 9 double fields, ServoSetpoint 13.
  EXPECT_GT(checked, 3 * (9 + 13));
}

TEST(AllFinite, IntegerAndFlagFieldsDoNotMatter) {
  MeasuredState m;
  m.seq = std::numeric_limits<std::uint64_t>::max();
  m.flags = 0xffffffffu;
  EXPECT_TRUE(all_finite(m));
  ServoSetpoint s;
  s.t = std::numeric_limits<double>::quiet_NaN();  // the stamp counts too
  EXPECT_FALSE(all_finite(s));
}

}  // namespace
}  // namespace hdrive::signals
