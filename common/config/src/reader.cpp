// Table-driven YAML reading (reader.h). Nodes are walked with const access only: yaml-cpp's
// non-const operator[] inserts a missing key.
#include "hdrive/config/reader.h"

#include <algorithm>
#include <ostream>
#include <set>
#include <stdexcept>

namespace hdrive::config {
namespace {

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

/// The names a table segment stands for: "x" -> {x}, "{x,y1}" -> {x, y1}.
std::vector<std::string_view> alternatives(std::string_view segment) {
  if (segment.size() >= 2 && segment.front() == '{' && segment.back() == '}')
    return split(segment.substr(1, segment.size() - 2), ',');
  return {segment};
}

bool segment_matches(std::string_view pattern, std::string_view name) {
  const auto alts = alternatives(pattern);
  return std::find(alts.begin(), alts.end(), name) != alts.end();
}

/// Whether the table name `pattern` covers the path `path` (both dotted).
bool matches(std::string_view pattern, std::string_view path) {
  const auto p = split(pattern, '.');
  const auto k = split(path, '.');
  if (p.size() != k.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!segment_matches(p[i], k[i])) return false;
  return true;
}

std::string join(std::string_view a, std::string_view b) {
  if (a.empty()) return std::string(b);
  if (b.empty()) return std::string(a);
  return std::string(a) + "." + std::string(b);
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

int line(const YAML::Node& n) { return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string default_expected(Type t) {
  switch (t) {
    case Type::map: return "a map";
    case Type::number: return "a number";
    case Type::integer: return "an integer";
    case Type::boolean: return "true or false";
    case Type::text: return "a string";
    case Type::choice: return "one of the documented values";
    case Type::path: return "a path";
    case Type::texts: return "a list of strings";
    case Type::integers: return "a list of integers";
  }
  return "a value";
}

std::string cell(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string_view type_name(Type t) noexcept {
  switch (t) {
    case Type::map: return "map";
    case Type::number: return "number";
    case Type::integer: return "integer";
    case Type::boolean: return "bool";
    case Type::text: return "text";
    case Type::choice: return "choice";
    case Type::path: return "path";
    case Type::texts: return "list of strings";
    case Type::integers: return "list of integers";
  }
  return "?";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // d[i][j]: distance between a[0..i) and b[0..j); three rows suffice for the transposition.
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

std::optional<std::string> near_miss(std::string_view typed, const std::vector<std::string>& candidates) {
  if (typed.size() < 3) return std::nullopt;
  const std::size_t allowed = typed.size() <= 5 ? 1 : 2;
  std::optional<std::string> best;
  std::size_t best_d = allowed + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(typed, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

void print_markdown(std::ostream& out, Table table, std::string_view root) {
  out << "| Key | Type | Unit | Bounds | Default | Meaning |\n|---|---|---|---|---|---|\n";
  for (const Key& k : table) {
    if (k.type == Type::map && k.meaning.empty()) continue;
    const std::string fallback = k.required ? "required" : k.fallback.empty() ? "none" : "`" + cell(k.fallback) + "`";
    out << "| `" << join(root, k.name) << "` | " << type_name(k.type) << " | " << cell(k.unit) << " | " << cell(k.bounds)
        << " | " << fallback << " | " << cell(k.meaning) << " |\n";
  }
}

Reader::Reader(const YAML::Node& map, Table table, std::string file, std::string root, KeyForm form)
    : map_(map), table_(table), file_(std::move(file)), root_(std::move(root)), form_(form) {
  if (!map_.IsMap())
    throw Error(file_, root_, "expected a map, got " + describe(map_), line(map_), {}, form_);
  check(map_, "");
}

void Reader::check(const YAML::Node& map, const std::string& path) const {
  for (const auto& kv : map) {
    // A list or map as a key would escape as YAML::BadConversion, without the file's name.
    if (!kv.first.IsScalar())
      throw Error(file_, join(root_, path) + ".?", "a key is not a name (a list or map)", line(kv.first), {}, form_);
    const std::string child = join(path, kv.first.Scalar());
    const Key* known = nullptr;
    for (const Key& k : table_)
      if (matches(k.name, child)) known = &k;
    if (known == nullptr && is_parent(child)) {  // a map only implied by its keys' names
      if (!kv.second.IsMap())
        throw Error(file_, join(root_, child), "expected a map, got " + describe(kv.second), line(kv.second), {}, form_);
      check(kv.second, child);
      continue;
    }
    if (known == nullptr) {
      std::set<std::string> siblings;  // the names the table allows at this level
      const std::size_t depth = path.empty() ? 0 : split(path, '.').size();
      for (const Key& k : table_) {
        const auto segs = split(k.name, '.');
        if (segs.size() <= depth) continue;
        bool under = true;
        const auto parent = split(path, '.');
        for (std::size_t i = 0; i < depth && under; ++i) under = segment_matches(segs[i], parent[i]);
        if (under)
          for (const auto alt : alternatives(segs[depth])) siblings.insert(std::string(alt));
      }
      const std::vector<std::string> names(siblings.begin(), siblings.end());
      std::string hint;
      if (const auto near = near_miss(kv.first.Scalar(), names)) {
        hint = "did you mean '" + *near + "'?";
      } else {
        hint = "known keys:";
        for (std::size_t i = 0; i < names.size(); ++i) hint += (i == 0 ? " " : ", ") + names[i];
      }
      throw Error(file_, join(root_, child), "unknown key", line(kv.first), hint, form_);
    }
    if (known->type == Type::map) {
      if (!kv.second.IsMap()) type_error(child, kv.second);
      check(kv.second, child);
    }
  }
}

bool Reader::is_parent(std::string_view path) const {
  const std::size_t depth = split(path, '.').size();
  for (const Key& k : table_) {
    const auto segs = split(k.name, '.');
    if (segs.size() <= depth) continue;
    std::string prefix;
    for (std::size_t i = 0; i < depth; ++i) prefix = join(prefix, segs[i]);
    if (matches(prefix, path)) return true;
  }
  return false;
}

const Key& Reader::key(std::string_view name) const {
  for (const Key& k : table_)
    if (matches(k.name, name)) return k;
  throw std::logic_error("config: key '" + full_key(name) + "' is not in its table");
}

std::string Reader::full_key(std::string_view key) const { return join(root_, key); }

YAML::Node Reader::node(std::string_view key) const {
  YAML::Node cur = map_;
  for (const auto seg : split(key, '.')) {
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& m = cur;  // const access: a missing key must not be inserted
    const YAML::Node next = m[std::string(seg)];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);  // operator= would assign into the node cur refers to (the file's own)
  }
  return cur;
}

bool Reader::has(std::string_view key) const {
  (void)this->key(key);
  return node(key).IsDefined();
}

int Reader::line_of(std::string_view key) const {
  std::string_view k = key;
  while (true) {
    const YAML::Node n = node(k);
    if (n.IsDefined()) return line(n);
    const std::size_t dot = k.rfind('.');
    if (dot == std::string_view::npos) return line(map_);
    k = k.substr(0, dot);
  }
}

void Reader::fail(std::string_view key, const std::string& problem, const std::string& hint) const {
  throw Error(file_, full_key(key), problem, line_of(key), hint, form_);
}

void Reader::fail_no_line(std::string_view key, const std::string& problem) const {
  throw Error(file_, full_key(key), problem, 0, {}, form_);
}

void Reader::require(std::string_view key) const {
  if (!has(key)) fail(key, "missing");
}

void Reader::type_error(std::string_view key, const YAML::Node& n) const {
  const Key& k = this->key(key);
  const std::string expected = k.expected.empty() ? default_expected(k.type) : std::string(k.expected);
  throw Error(file_, full_key(key), "expected " + expected + ", got " + describe(n), line(n), {}, form_);
}

YAML::Node Reader::scalar_node(std::string_view key) const {
  const YAML::Node n = node(key);
  if (n.IsDefined() && !n.IsScalar()) type_error(key, n);
  return n;
}

template <class T>
bool Reader::read(std::string_view key, T& out) const {
  const Key& k = this->key(key);
  const YAML::Node n = scalar_node(key);
  if (!n.IsDefined()) {
    if (k.required) fail(key, "missing");
    return false;
  }
  try {
    out = n.as<T>();
  } catch (const YAML::Exception&) {
    type_error(key, n);
  }
  return true;
}

template bool Reader::read<double>(std::string_view, double&) const;
template bool Reader::read<int>(std::string_view, int&) const;
template bool Reader::read<std::int64_t>(std::string_view, std::int64_t&) const;
template bool Reader::read<bool>(std::string_view, bool&) const;
template bool Reader::read<std::string>(std::string_view, std::string&) const;

std::optional<std::string> Reader::scalar(std::string_view key) const {
  std::string out;
  if (!read(key, out)) return std::nullopt;
  return out;
}

std::optional<std::vector<std::string>> Reader::texts(std::string_view key) const {
  const Key& k = this->key(key);
  const YAML::Node n = node(key);
  if (!n.IsDefined()) {
    if (k.required) fail(key, "missing");
    return std::nullopt;
  }
  if (!n.IsSequence()) type_error(key, n);
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.IsScalar()) type_error(key, item);
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<int> Reader::int_list(std::string_view key, std::size_t count) const {
  require(key);
  const YAML::Node n = node(key);
  const std::string problem = "expected a list of " + std::to_string(count) + " integers";
  if (!n.IsSequence() || n.size() != count) fail(key, problem);
  std::vector<int> out;
  for (const auto& item : n) {
    try {
      out.push_back(item.as<int>());
    } catch (const YAML::Exception&) {
      fail(key, problem);
    }
  }
  return out;
}

}  // namespace hdrive::config
