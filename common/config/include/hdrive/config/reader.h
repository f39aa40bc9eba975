// A table-driven reader of one YAML mapping. The table lists every key (relative dotted path; a
// segment may be a brace list, `encoders.{x,y1,y2,link}.sign`), its type, unit, bounds, default and
// meaning: it is what the reader accepts (any other key is an error with "did you mean 'X'?" for a
// near miss) and what docs print (`hdrive config-keys --doc SECTION`, print_markdown()).
// Bounds are documentation of the owner's validate(), which also checks configurations that come
// from the environment, flags or code; the reader checks presence, structure and types.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hdrive/config/error.h"

namespace hdrive::config {

enum class Type : std::uint8_t { map, number, integer, boolean, text, choice, path, texts, integers };

/// The type as the docs write it ("number", "list of strings", ...).
[[nodiscard]] std::string_view type_name(Type t) noexcept;

struct Key {
  std::string_view name;      ///< dotted path below the table's root
  Type type;
  std::string_view unit;      ///< SI unit or counts ("" none)
  std::string_view bounds;    ///< what validate() accepts ("" any value of the type)
  std::string_view fallback;  ///< the default as written in YAML ("" none)
  std::string_view meaning;
  bool required = false;      ///< required whenever its mapping is read
  std::string_view expected = {};  ///< "expected X" of a type error ("" from the type)
};

using Table = std::span<const Key>;

/// Optimal-string-alignment edit distance (insertions, deletions, substitutions, transpositions).
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);
/// The candidate nearest `typed`, if near enough to be a misspelling (1 edit for names of up to 5
/// characters, 2 beyond; none for names shorter than 3).
[[nodiscard]] std::optional<std::string> near_miss(std::string_view typed, const std::vector<std::string>& candidates);

/// `| Key | Type | Unit | Bounds | Default | Meaning |`, one row per key (maps only when they have a
/// meaning); keys written as `root.name` when root is not empty.
void print_markdown(std::ostream& out, Table table, std::string_view root = {});

class Reader {
 public:
  /// Checks that `map` is a mapping and that every key in it (and in its nested maps) is in the
  /// table; throws Error naming `file` and the key `root.path` otherwise.
  Reader(const YAML::Node& map, Table table, std::string file, std::string root, KeyForm form = KeyForm::plain);

  /// Present and not null.
  [[nodiscard]] bool has(std::string_view key) const;
  /// Reads key into out when present (returns true); a required key absent throws "missing".
  /// T: double, int, std::int64_t, bool, std::string.
  template <class T>
  bool read(std::string_view key, T& out) const;
  /// The key's text, whatever scalar type the table gives it (for values the caller converts).
  [[nodiscard]] std::optional<std::string> scalar(std::string_view key) const;
  /// A list of scalars as text (absent: nullopt).
  [[nodiscard]] std::optional<std::vector<std::string>> texts(std::string_view key) const;
  /// A list of exactly N integers (required).
  template <std::size_t N>
  [[nodiscard]] std::array<int, N> integers(std::string_view key) const;
  /// Throws "missing" unless key is present.
  void require(std::string_view key) const;

  /// Throws Error for root.key; the line is the key's, else its nearest present parent's.
  [[noreturn]] void fail(std::string_view key, const std::string& problem, const std::string& hint = {}) const;
  /// Like fail(), without a line.
  [[noreturn]] void fail_no_line(std::string_view key, const std::string& problem) const;
  [[nodiscard]] std::string full_key(std::string_view key) const;
  [[nodiscard]] const Key& key(std::string_view name) const;  ///< std::logic_error if not in the table
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  void check(const YAML::Node& map, const std::string& path) const;
  /// Whether path is a map implied by the names of deeper keys (`axes` of `axes.x.gain`).
  [[nodiscard]] bool is_parent(std::string_view path) const;
  [[nodiscard]] YAML::Node node(std::string_view key) const;
  [[nodiscard]] YAML::Node scalar_node(std::string_view key) const;
  [[nodiscard]] int line_of(std::string_view key) const;
  [[noreturn]] void type_error(std::string_view key, const YAML::Node& n) const;
  [[nodiscard]] std::vector<int> int_list(std::string_view key, std::size_t n) const;

  YAML::Node map_;
  Table table_;
  std::string file_, root_;
  KeyForm form_;
};

template <std::size_t N>
std::array<int, N> Reader::integers(std::string_view key) const {
  const std::vector<int> v = int_list(key, N);
  std::array<int, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
  return out;
}

}  // namespace hdrive::config
