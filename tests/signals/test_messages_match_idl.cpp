// The middleware-free message structs must list exactly the IDL's fields, in the IDL's order,
// with matching kinds: parse idl/hdrive.idl here and compare.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "hdrive/signals/reflect.h"

namespace {

using namespace hdrive::signals;

struct IdlField {
  std::string type;
  std::string name;
};

std::map<std::string, std::vector<IdlField>> parse_idl_structs() {
  std::ifstream in(std::string(HDRIVE_SOURCE_DIR) + "/idl/hdrive.idl");
  EXPECT_TRUE(in.good());
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = std::regex_replace(buf.str(), std::regex("//[^\n]*"), "");
  std::map<std::string, std::vector<IdlField>> structs;
  const std::regex struct_re(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex field_re(R"((?:@key\s+)?((?:unsigned\s+)?(?:long\s+long|long|double|boolean|string<\d+>|\w+))\s+(\w+)\s*;)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), struct_re); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2];
    auto& fields = structs[(*it)[1]];
    for (auto f = std::sregex_iterator(body.begin(), body.end(), field_re); f != std::sregex_iterator(); ++f) {
      fields.push_back({std::regex_replace(std::string((*f)[1]), std::regex(R"(\s+)"), " "), (*f)[2]});
    }
  }
  return structs;
}

template <typename Field>
std::string expected_idl_type() {
  if constexpr (std::is_same_v<Field, double>) return "double";
  if constexpr (std::is_same_v<Field, bool>) return "boolean";
  if constexpr (std::is_same_v<Field, std::uint64_t>) return "unsigned long long";
  if constexpr (std::is_same_v<Field, std::uint32_t>) return "unsigned long";
  if constexpr (std::is_same_v<Field, Text31>) return "string<31>";
  if constexpr (std::is_same_v<Field, Text127>) return "string<127>";
  if constexpr (std::is_same_v<Field, Text255>) return "string<255>";
  if constexpr (std::is_same_v<Field, PlantSource>) return "PlantSource";
  if constexpr (std::is_same_v<Field, Lifecycle>) return "Lifecycle";
  if constexpr (std::is_same_v<Field, SupervisorState>) return "SupervisorState";
  if constexpr (std::is_same_v<Field, CommandKind>) return "CommandKind";
  if constexpr (std::is_same_v<Field, Severity>) return "Severity";
  if constexpr (std::is_same_v<Field, ParameterOp>) return "ParameterOp";
  return "?";
}

TEST(Messages, EveryStructMatchesTheIdl) {
  const auto idl = parse_idl_structs();
  std::size_t checked = 0;
  for_each_message([&]<typename T>() {
    const std::string name(Reflect<T>::idl);
    SCOPED_TRACE(name);
    ASSERT_TRUE(idl.count(name)) << name << " missing from the IDL";
    const auto& fields = idl.at(name);
    std::size_t i = 0;
    T msg{};
    Reflect<T>::visit(msg, [&](const char* field, const char*, const char*, const auto& f) {
      ASSERT_LT(i, fields.size()) << "extra field " << field;
      EXPECT_EQ(fields[i].name, field);
      EXPECT_EQ(fields[i].type, expected_idl_type<std::remove_cvref_t<decltype(f)>>()) << field;
      ++i;
    });
    EXPECT_EQ(i, fields.size()) << "fields missing in the C++ list";
    ++checked;
  });
  EXPECT_EQ(checked, 17u);  // every message of HDRIVE_MESSAGES
  EXPECT_GE(idl.size(), checked);
}

TEST(Messages, FastPathTypesAreFixedSizeAndTriviallyCopyable) {
  static_assert(std::is_trivially_copyable_v<MeasuredState>);
  static_assert(std::is_trivially_copyable_v<CurrentCommand>);
  static_assert(std::is_trivially_copyable_v<ServoSetpoint>);
  static_assert(std::is_trivially_copyable_v<ServiceStatus>);
  SUCCEED();
}

}  // namespace
