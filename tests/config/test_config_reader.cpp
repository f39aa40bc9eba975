// The table-driven configuration reader: unknown keys with "did you mean", types, required keys,
// error texts, brace-list keys and the Markdown table.
#include <gtest/gtest.h>

#include <sstream>

#include "hdrive/config/reader.h"

namespace hdrive::config {
namespace {

constexpr Key kTable[] = {
    {"period", Type::number, "s", "> 0", "0.0005", "sample period"},
    {"domain", Type::integer, "", "0..232", "0", "DDS domain id"},
    {"multicast", Type::boolean, "", "", "true", "multicast discovery", false, "true|false"},
    {"name", Type::text, "", "", "", "a name", true},
    {"peers", Type::texts, "", "", "[]", "peers", false, "a list of addresses"},
    {"qos", Type::map, "", "", "", ""},
    {"qos.depth", Type::integer, "samples", "1..1024", "8", "history depth"},
    {"axes.{x,y1}.gain", Type::number, "A/V", "> 0", "", "gain", true},
    {"channels", Type::integers, "", ">= 0", "", "channels"},
    {"shm", Type::choice, "", "on|off|auto", "auto", "shared memory", false, "on|off|auto"},
};

std::string error_of(const std::string& yaml, KeyForm form = KeyForm::plain) {
  try {
    const Reader r(YAML::Load(yaml), kTable, "f.yaml", "root", form);
    std::string name;
    (void)r.read("name", name);
    double d = 0;
    int i = 0;
    bool b = false;
    (void)r.read("period", d);
    (void)r.read("domain", i);
    (void)r.read("multicast", b);
    (void)r.read("qos.depth", i);
    (void)r.texts("peers");
    if (r.has("channels")) (void)r.integers<2>("channels");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndTranspositions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("", "ab"), 2u);
  EXPECT_EQ(edit_distance("period", "perod"), 1u);    // deletion
  EXPECT_EQ(edit_distance("period", "perriod"), 1u);  // insertion
  EXPECT_EQ(edit_distance("period", "pariod"), 1u);   // substitution
  EXPECT_EQ(edit_distance("domain", "domian"), 1u);   // transposition
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("abc", "xyz"), 3u);
}

TEST(NearMiss, SuggestsOnlyCloseNames) {
  const std::vector<std::string> names{"domain", "partition", "peers", "shm"};
  EXPECT_EQ(near_miss("domian", names), "domain");
  EXPECT_EQ(near_miss("partiton", names), "partition");
  EXPECT_EQ(near_miss("peer", names), "peers");
  EXPECT_EQ(near_miss("dmn", names), std::nullopt);       // 3 edits from domain
  EXPECT_EQ(near_miss("xyz", names), std::nullopt);
  EXPECT_EQ(near_miss("sh", names), std::nullopt);        // too short to guess
  EXPECT_EQ(near_miss("paers", names), "peers");          // 1 edit (short names allow 1)
  EXPECT_EQ(near_miss("pxxrs", names), std::nullopt);     // 2 edits from a 5-letter name
}

TEST(Reader, ReadsTypedValuesAndKeepsDefaultsOfAbsentKeys) {
  const Reader r(YAML::Load("name: rig\nperiod: 0.001\nqos: {depth: 4}\naxes: {x: {gain: 2}}\nchannels: [3, 4]\n"
                            "peers: [a, b]\n"),
                 kTable, "f.yaml", "root");
  std::string name;
  double period = 5.0;
  int depth = 0, domain = 7;
  bool multicast = true;
  double gain = 0;
  EXPECT_TRUE(r.read("name", name));
  EXPECT_EQ(name, "rig");
  EXPECT_TRUE(r.read("period", period));
  EXPECT_DOUBLE_EQ(period, 0.001);
  EXPECT_TRUE(r.read("qos.depth", depth));
  EXPECT_EQ(depth, 4);
  EXPECT_FALSE(r.read("domain", domain));
  EXPECT_EQ(domain, 7);
  EXPECT_FALSE(r.read("multicast", multicast));
  EXPECT_TRUE(r.read("axes.x.gain", gain));
  EXPECT_DOUBLE_EQ(gain, 2.0);
  EXPECT_EQ(r.integers<2>("channels"), (std::array<int, 2>{3, 4}));
  EXPECT_EQ(r.texts("peers"), (std::vector<std::string>{"a", "b"}));
  EXPECT_FALSE(r.has("shm"));
  EXPECT_THROW((void)r.has("nonsense"), std::logic_error);  // a key the table lacks is a bug
}

TEST(Reader, UnknownKeysSayDidYouMeanOrListTheKnownOnes) {
  EXPECT_EQ(error_of("name: a\nperod: 1\n"), "f.yaml: root.perod: unknown key (line 2); did you mean 'period'?");
  EXPECT_EQ(error_of("name: a\nqos:\n  dpeth: 1\n"), "f.yaml: root.qos.dpeth: unknown key (line 3); did you mean 'depth'?");
  EXPECT_EQ(error_of("name: a\nqos: {zzz: 1}\n"), "f.yaml: root.qos.zzz: unknown key (line 2); known keys: depth");
  EXPECT_EQ(error_of("name: a\naxes: {y2: {gain: 1}}\n"),
            "f.yaml: root.axes.y2: unknown key (line 2); known keys: x, y1");
  EXPECT_EQ(error_of("name: a\naxes: {x: {gian: 1}}\n"),
            "f.yaml: root.axes.x.gian: unknown key (line 2); did you mean 'gain'?");
  EXPECT_EQ(error_of("name: a\nwhatever: 1\n"),
            "f.yaml: root.whatever: unknown key (line 2); known keys: axes, channels, domain, multicast, name, peers, "
            "period, qos, shm");
  EXPECT_EQ(error_of("name: a\n[1]: 2\n"), "f.yaml: root.?: a key is not a name (a list or map) (line 2)");
}

TEST(Reader, TypeErrorsSayWhatWasExpectedAndWhere) {
  EXPECT_EQ(error_of("name: a\nperiod: fast\n"), "f.yaml: root.period: expected a number, got 'fast' (line 2)");
  EXPECT_EQ(error_of("name: a\ndomain: 2.5\n"), "f.yaml: root.domain: expected an integer, got '2.5' (line 2)");
  EXPECT_EQ(error_of("name: a\nmulticast: maybe\n"), "f.yaml: root.multicast: expected true|false, got 'maybe' (line 2)");
  EXPECT_EQ(error_of("name: a\nperiod: [1]\n"), "f.yaml: root.period: expected a number, got a list (line 2)");
  EXPECT_EQ(error_of("name: a\npeers: x\n"), "f.yaml: root.peers: expected a list of addresses, got 'x' (line 2)");
  EXPECT_EQ(error_of("name: a\nqos: 3\n"), "f.yaml: root.qos: expected a map, got '3' (line 2)");
  EXPECT_EQ(error_of("name: a\nchannels: [1]\n"), "f.yaml: root.channels: expected a list of 2 integers (line 2)");
  EXPECT_EQ(error_of("[1, 2]\n"), "f.yaml: root: expected a map, got a list (line 1)");
}

TEST(Reader, RequiredKeysAreMissingWhenAbsent) {
  EXPECT_EQ(error_of("period: 1\n"), "f.yaml: root.name: missing (line 1)");
  const Reader r(YAML::Load("axes: {x: {}}\n"), kTable, "f.yaml", "root");
  double gain = 0;
  try {
    (void)r.read("axes.x.gain", gain);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.yaml: root.axes.x.gain: missing (line 1)");
    EXPECT_EQ(e.file(), "f.yaml");
    EXPECT_EQ(e.key(), "root.axes.x.gain");
    EXPECT_EQ(e.problem(), "missing");
    EXPECT_EQ(e.line(), 1);
  }
}

TEST(Reader, QuotedKeyForm) {
  EXPECT_EQ(error_of("name: a\nperod: 1\n", KeyForm::quoted),
            "f.yaml: key 'root.perod': unknown key (line 2); did you mean 'period'?");
}

TEST(Error, FormatsFileKeyProblemLineAndHint) {
  EXPECT_STREQ(Error("f", "k", "bad").what(), "f: k: bad");
  EXPECT_STREQ(Error("f", "k", "bad", 3).what(), "f: k: bad (line 3)");
  EXPECT_STREQ(Error("f", "k", "bad", 3, "try x").what(), "f: k: bad (line 3); try x");
  EXPECT_STREQ(Error("f", "", "no such file").what(), "f: no such file");
  EXPECT_STREQ(Error("whole message").what(), "whole message");
}

TEST(Markdown, OneRowPerKeyWithEscapedBars) {
  std::ostringstream out;
  print_markdown(out, kTable, "root");
  const std::string md = out.str();
  EXPECT_EQ(md.rfind("| Key | Type | Unit | Bounds | Default | Meaning |\n|---|---|---|---|---|---|\n", 0), 0u);
  EXPECT_NE(md.find("| `root.period` | number | s | > 0 | `0.0005` | sample period |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `root.name` | text |  |  | required | a name |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `root.shm` | choice |  | on\\|off\\|auto | `auto` | shared memory |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `root.axes.{x,y1}.gain` |"), std::string::npos) << md;
  EXPECT_EQ(md.find("`root.qos`"), std::string::npos) << md;  // a map without a meaning of its own
  EXPECT_NE(md.find("| `root.channels` | list of integers |  | >= 0 | none | channels |\n"), std::string::npos) << md;
}

}  // namespace
}  // namespace hdrive::config
