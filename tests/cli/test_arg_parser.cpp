#include "hdrive/cli/arg_parser.h"

#include <gtest/gtest.h>

#include <vector>

namespace {

struct Args {
  std::string file;
  std::string mode = "a";
  double rate = 2000.0;
  int count = 1;
  bool verbose = false;
};

hdrive::cli::ParseOutcome parse(Args& a, std::vector<const char*> argv) {
  hdrive::cli::ArgParser p("prog", "test");
  p.positional("FILE", &a.file, "input");
  p.choice("mode", &a.mode, {"a", "b"}, "mode");
  p.option("rate", &a.rate, "HZ", "rate", 1.0, 10000.0);
  p.option("count", &a.count, "N", "count", 0, 5);
  p.flag("verbose", &a.verbose, "talk");
  argv.insert(argv.begin(), "prog");
  return p.parse(static_cast<int>(argv.size()), argv.data());
}

TEST(ArgParser, ParsesAllKinds) {
  Args a;
  const auto r = parse(a, {"in.db", "--mode", "b", "--rate=500", "--count", "3", "--verbose"});
  EXPECT_TRUE(r.run);
  EXPECT_EQ(a.file, "in.db");
  EXPECT_EQ(a.mode, "b");
  EXPECT_DOUBLE_EQ(a.rate, 500.0);
  EXPECT_EQ(a.count, 3);
  EXPECT_TRUE(a.verbose);
}

TEST(ArgParser, RejectsBadInputWithExitCode2) {
  for (const auto& argv : std::vector<std::vector<const char*>>{
           {"f", "--mode", "c"},       // not a choice
           {"f", "--rate", "0.5"},     // below min
           {"f", "--rate", "nan"},     // not finite
           {"f", "--rate", "12x"},     // trailing junk
           {"f", "--count", "9"},      // above max
           {"f", "--bogus"},           // unknown
           {"f", "--rate"},            // missing value
           {"f", "--verbose=1"},       // flag with value
           {},                         // missing positional
           {"f", "g"}}) {              // extra positional
    Args a;
    const auto r = parse(a, argv);
    EXPECT_FALSE(r.run);
    EXPECT_EQ(r.exit_code, 2);
  }
}

TEST(ArgParser, HelpExitsZeroAndListsOptions) {
  Args a;
  testing::internal::CaptureStdout();
  const auto r = parse(a, {"--help"});
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_FALSE(r.run);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(out.find("--rate HZ"), std::string::npos);
  EXPECT_NE(out.find("--mode a|b"), std::string::npos);
}

}  // namespace

namespace {

TEST(ArgParser, RepeatedOptionKeepsEveryValueInOrder) {
  std::vector<std::string> sets;
  hdrive::cli::ArgParser p("prog", "test");
  p.repeated("set-at", &sets, "K:S.N=V", "a change");
  const char* argv[] = {"prog", "--set-at", "1:a.b=2", "--set-at=5:c.d=6"};
  ASSERT_TRUE(p.parse(4, argv).run);
  EXPECT_EQ(sets, (std::vector<std::string>{"1:a.b=2", "5:c.d=6"}));
  const char* missing[] = {"prog", "--set-at"};
  EXPECT_EQ(p.parse(2, missing).exit_code, 2);
}

}  // namespace

namespace {

TEST(ArgParser, RemainingCollectsTheExtraPositionals) {
  std::string action;
  std::vector<std::string> rest;
  hdrive::cli::ArgParser p("prog", "test");
  p.positional("ACTION", &action, "what");
  p.remaining("ARG", &rest, "the rest");
  const char* argv[] = {"prog", "set", "k0", "-0.5", "k1", "3"};
  ASSERT_TRUE(p.parse(6, argv).run);
  EXPECT_EQ(action, "set");
  EXPECT_EQ(rest, (std::vector<std::string>{"k0", "-0.5", "k1", "3"}));
  EXPECT_NE(p.help().find("[ARG ...]"), std::string::npos);
}

}  // namespace
