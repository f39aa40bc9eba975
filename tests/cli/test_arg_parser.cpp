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

namespace {

TEST(ArgParser, CustomOptionChecksEachValueAndNamesTheOptionInItsError) {
  std::vector<std::string> seen;
  hdrive::cli::ArgParser p("prog", "test");
  p.custom("even", "N", "an even number, repeatable", [&seen](const std::string& v) {
    if (v.empty() || (v.back() - '0') % 2 != 0) return "'" + v + "' is odd";
    seen.push_back(v);
    return std::string();
  });
  const char* good[] = {"prog", "--even", "2", "--even=14"};
  ASSERT_TRUE(p.parse(4, good).run);
  EXPECT_EQ(seen, (std::vector<std::string>{"2", "14"}));
  const char* bad[] = {"prog", "--even", "3"};
  testing::internal::CaptureStderr();
  const auto r = p.parse(3, bad);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(r.run);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(err, "prog: option '--even': '3' is odd (try 'prog --help')\n");
}

TEST(ArgParser, SectionsFollowTheMainOptionsInHelp) {
  std::string a, b, c;
  hdrive::cli::ArgParser p("prog", "test");
  p.section("group one");
  p.option("one", &a, "A", "in group one");
  p.section("");
  p.option("main", &b, "B", "a main option declared after the group");
  p.section("group two");
  p.option("two", &c, "C", "in group two");
  const std::string h = p.help();
  const std::size_t main = h.find("--main B"), one = h.find("\ngroup one:\n  --one A"), two = h.find("\ngroup two:\n  --two C");
  ASSERT_NE(main, std::string::npos) << h;
  ASSERT_NE(one, std::string::npos) << h;
  ASSERT_NE(two, std::string::npos) << h;
  EXPECT_LT(main, one);
  EXPECT_LT(one, two);
}

TEST(ArgParser, ParseKnownPassesWhatItDoesNotKnowOnInOrder) {
  std::string domain;
  std::vector<std::string> unknown;
  hdrive::cli::ArgParser p("prog", "test");
  p.option("domain", &domain, "N", "known");
  const char* argv[] = {"prog", "set", "--wait", "--domain", "7", "--at=3", "x", "--help"};
  ASSERT_TRUE(p.parse_known(8, argv, &unknown).run);
  EXPECT_EQ(domain, "7");
  EXPECT_EQ(unknown, (std::vector<std::string>{"set", "--wait", "--at=3", "x", "--help"}));
}

}  // namespace
