// ConfigSection: an unread key is an error with "did you mean" the nearest key that was read, and
// every error is a config::Error naming file, key and line.
#include <gtest/gtest.h>

#include "hdrive/service/config_section.h"

namespace hdrive::service {
namespace {

std::string finish_error(const std::string& yaml) {
  ConfigSection s(YAML::Load(yaml), "d.yaml", "services.servo");
  (void)s.number("current_limit", 5.0);
  (void)s.integer("priority", 0);
  try {
    s.finish();
  } catch (const config::Error& e) {  // the one type (ConfigError derives from it)
    return e.what();
  }
  return "no error";
}

TEST(ConfigSection, UnknownKeySaysDidYouMean) {
  EXPECT_EQ(finish_error("current_limit: 3\ncurent_limit: 4\n"),
            "d.yaml: services.servo.curent_limit: unknown key (check its spelling against docs/deployment.md) (line 2); "
            "did you mean 'current_limit'?");
  EXPECT_EQ(finish_error("zzz: 1\n"),
            "d.yaml: services.servo.zzz: unknown key (check its spelling against docs/deployment.md) (line 1)");
  EXPECT_EQ(finish_error("priority: 2\n"), "no error");
}

TEST(ConfigSection, ErrorsAreConfigErrorsWithFileKeyAndLine) {
  ConfigSection s(YAML::Load("a: 1\nlimit: -2\n"), "d.yaml", "services.servo");
  (void)s.number("a", 0.0);
  try {
    (void)s.number("limit", 1.0, 0.0);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "d.yaml");
    EXPECT_EQ(e.key(), "services.servo.limit");
    EXPECT_EQ(e.line(), 2);
    EXPECT_STREQ(e.what(), "d.yaml: services.servo.limit: must be >= 0.000000, got -2 (line 2)");
  }
}

}  // namespace
}  // namespace hdrive::service
