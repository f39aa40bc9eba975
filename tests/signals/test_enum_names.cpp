// The enumerations' names (signals/enums.h) against idl/hdrive.idl: one name per IDL enumerator,
// in IDL order (the wire value), and name_of / enum_from_name inverse of each other.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hdrive/signals/enums.h"

namespace hdrive::signals {
namespace {

/// The enumerators of `enum NAME { ... };` in the IDL, common prefix stripped, lower case.
std::vector<std::string> idl_enumerators(const std::string& name) {
  std::ifstream in(std::string(HDRIVE_SOURCE_DIR) + "/idl/hdrive.idl");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::smatch m;
  if (!std::regex_search(s, m, std::regex("enum " + name + R"(\s*\{([^}]*)\})"))) return {};
  std::vector<std::string> out;
  const std::string body = m[1];
  const std::regex word(R"([A-Z][A-Z0-9_]*)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), word); it != std::sregex_iterator(); ++it) out.push_back(it->str());
  std::size_t prefix = out.empty() ? 0 : out[0].size();
  for (const auto& e : out) prefix = std::min(prefix, static_cast<std::size_t>(std::mismatch(e.begin(), e.end(), out[0].begin()).first - e.begin()));
  while (prefix > 0 && out[0][prefix - 1] != '_') --prefix;  // whole words only
  for (auto& e : out) {
    e = e.substr(prefix);
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  }
  return out;
}

template <typename E>
void expect_names_match_idl(const std::string& idl_name) {
  const auto idl = idl_enumerators(idl_name);
  const auto names = EnumNames<E>::names;
  ASSERT_EQ(idl.size(), names.size()) << idl_name;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string n = names[i];
    std::replace(n.begin(), n.end(), '-', '_');  // "select-plant" is COMMAND_SELECT_PLANT
    EXPECT_EQ(n, idl[i]) << idl_name << " value " << i;
    EXPECT_EQ(enum_from_name<E>(names[i]), static_cast<E>(i)) << names[i];
    EXPECT_STREQ(name_of(static_cast<E>(i)), names[i]);
  }
  EXPECT_STREQ(name_of(static_cast<E>(names.size())), "unknown");
  EXPECT_STREQ(name_of(static_cast<E>(-1)), "unknown");
  EXPECT_FALSE(enum_from_name<E>("no-such-name").has_value());
}

TEST(EnumNames, MatchTheIdlInOrder) {
  expect_names_match_idl<PlantSource>("PlantSource");
  expect_names_match_idl<Lifecycle>("Lifecycle");
  expect_names_match_idl<SupervisorState>("SupervisorState");
  expect_names_match_idl<CommandKind>("CommandKind");
  expect_names_match_idl<Severity>("Severity");
  expect_names_match_idl<ParameterOp>("ParameterOp");
}

}  // namespace
}  // namespace hdrive::signals
