// Messages as log rows (the log's view of hdrive/signals messages; signals knows nothing of the log): the table schema of a topic and one message as one row, both from the
// message's field list, so `hdrive simulate` and the logger service write identical tables.
// Column order is t first, then the remaining fields in IDL order (the log requires t first).
#pragma once

#include <array>
#include <cstdint>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "hdrive/log/log_reader.h"
#include "hdrive/log/table_spec.h"
#include "hdrive/log/value.h"
#include "hdrive/signals/reflect.h"

namespace hdrive::log {

template <typename Field>
constexpr ColumnType column_type() {
  if constexpr (std::is_same_v<Field, double>) {
    return ColumnType::real;
  } else if constexpr (signals::is_text_v<Field>) {
    return ColumnType::text;
  } else {
    static_assert(std::is_integral_v<Field> || std::is_enum_v<Field>, "unsupported field type");
    return ColumnType::integer;
  }
}

template <typename Field>
Value cell(const Field& field) {
  if constexpr (std::is_same_v<Field, double>) {
    return field;
  } else if constexpr (signals::is_text_v<Field>) {
    return field.view();
  } else if constexpr (std::is_enum_v<Field>) {
    return static_cast<std::int64_t>(static_cast<std::underlying_type_t<Field>>(field));
  } else {
    return static_cast<std::int64_t>(field);
  }
}

/// Table schema of message T. Every table starts with t; for messages without a t field
/// (status, commands) it holds the time the row was recorded (to_row's `t_fallback`).
template <typename T>
TableSpec table_spec() {
  TableSpec spec{std::string(signals::table_name(signals::Reflect<T>::topic)), {}};
  spec.columns.push_back({"t", ColumnType::real, "s", "time"});
  T probe{};
  signals::Reflect<T>::visit(probe, [&](const char* name, const char* unit, const char* doc, const auto& f) {
    if (std::string_view(name) == "t") {
      spec.columns.front().description = doc;
      return;
    }
    using Field = std::remove_cvref_t<decltype(f)>;
    spec.columns.push_back({name, column_type<Field>(), unit, doc});
  });
  return spec;
}

using Row = std::array<Value, kMaxColumns>;

/// Fills `row` with msg in table_spec<T>() order; returns the used part. `t_fallback` is the
/// time written for messages without a t field (status, commands: the receive time).
template <typename T>
std::span<const Value> to_row(const T& msg, Row& row, double t_fallback = 0.0) {
  std::size_t n = 1;
  row[0] = t_fallback;
  signals::Reflect<T>::visit(msg, [&](const char* name, const char*, const char*, const auto& f) {
    if (std::string_view(name) == "t") {
      row[0] = cell(f);
    } else {
      row[n++] = cell(f);
    }
  });
  return {row.data(), n};
}

/// The inverse of to_row: message T read back from a table of the log (its columns found by
/// name once, at construction), so a run can be published again (`hdrive log play`). A logged
/// NaN (NULL) reads back as NaN; INTEGER and enum fields from their exact values.
template <typename T>
class RowDecoder {
 public:
  /// Throws std::invalid_argument naming the column when `table` lacks one of T's fields.
  explicit RowDecoder(const TableData& table) : table_(&table) {
    std::size_t n = 0;
    T probe{};
    signals::Reflect<T>::visit(probe, [&](const char* name, const char*, const char*, const auto&) {
      index_[n++] = index_of(std::string_view(name));
    });
  }

  [[nodiscard]] T operator()(std::size_t row) const {
    T msg{};
    std::size_t n = 0;
    signals::Reflect<T>::visit(msg, [&](const char*, const char*, const char*, auto& f) {
      const ColumnData& c = table_->columns[index_[n++]];
      using Field = std::remove_cvref_t<decltype(f)>;
      if constexpr (std::is_same_v<Field, double>) {
        f = c.values[row];
      } else if constexpr (signals::is_text_v<Field>) {
        f.assign(c.text[row]);
      } else if constexpr (std::is_enum_v<Field>) {
        f = static_cast<Field>(static_cast<std::underlying_type_t<Field>>(std::llround(c.values[row])));
      } else {
        f = std::isfinite(c.values[row]) ? static_cast<Field>(std::llround(c.values[row])) : Field{};
      }
    });
    return msg;
  }

 private:
  std::size_t index_of(std::string_view name) const {
    for (std::size_t i = 0; i < table_->columns.size(); ++i)
      if (table_->columns[i].spec.name == name) return i;
    throw std::invalid_argument("table " + table_->topic + " has no column " + std::string(name));
  }
  const TableData* table_;
  std::array<std::size_t, kMaxColumns> index_{};
};

}  // namespace hdrive::log
