// The one table of event and fault codes (signals/event_codes.h): one number, one name each, and
// no service sends a code of its own outside it.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "hdrive/signals/event_codes.h"

namespace hdrive::signals {
namespace {

TEST(EventCodes, OneNumberOneName) {
  std::set<std::uint32_t> codes;
  std::set<std::string_view> names;
  for (const auto& e : kEventCodes) {
    EXPECT_TRUE(codes.insert(e.code).second) << "code " << e.code << " twice";
    EXPECT_TRUE(names.insert(e.name).second) << "name " << e.name << " twice";
    EXPECT_NE(e.code, 0u) << e.name << ": 0 means no fault";
    EXPECT_FALSE(e.meaning.empty()) << e.name;
  }
}

TEST(EventCodes, NamesByCode) {
  EXPECT_EQ(event_code_name(code(EventCode::measured_missing)), "measured_missing");
  EXPECT_EQ(event_code_name(code(EventCode::incompatible_qos)), "incompatible_qos");
  EXPECT_EQ(event_code_name(0), "none");
  EXPECT_EQ(event_code_name(9999), "unknown");
  EXPECT_EQ(event_code_info(9999), nullptr);
  // The codes of the three services whose "1" once meant three things are now three codes.
  EXPECT_NE(code(EventCode::command_watchdog), code(EventCode::measured_missing));
  EXPECT_NE(code(EventCode::measured_missing), code(EventCode::supervisor_fault));
  EXPECT_NE(code(EventCode::supervisor_fault), code(EventCode::log_storage_failed));
}

// Every post_event and set_fault in the services and the service library takes its code from the
// table: a literal number there (other than set_fault(0, ...): no fault) is a code outside it.
TEST(EventCodes, NoServiceSendsALiteralCode) {
  const std::regex literal(R"((post_event\(\s*signals::Severity::\w+\s*,|set_fault\()\s*[1-9][0-9]*u?\s*,)");
  const std::regex ternary(R"((post_event|set_fault)\([^;]*?\?\s*[1-9][0-9]*u?\s*:)");  // cond ? 10u : 11u
  int files = 0;
  for (const char* dir : {"services", "common/service"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(HDRIVE_SOURCE_DIR) + "/" + dir)) {
      if (entry.path().extension() != ".cpp" && entry.path().extension() != ".h") continue;
      if (entry.path().string().find("node_modules") != std::string::npos) continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      const std::string s = text.str();
      ++files;
      for (const std::regex* r : {&literal, &ternary}) {
        for (auto it = std::sregex_iterator(s.begin(), s.end(), *r); it != std::sregex_iterator(); ++it) {
          ADD_FAILURE() << entry.path() << ": a literal code: " << it->str();
        }
      }
    }
  }
  EXPECT_GT(files, 20) << "the scan found the sources";
}

}  // namespace
}  // namespace hdrive::signals
