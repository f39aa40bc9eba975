// One cell of a log row: a REAL, an INTEGER or a TEXT value (see ColumnType).
#pragma once

#include <cstdint>
#include <string_view>
#include <variant>

namespace hdrive::log {

/// A cell value. Fixed size and non-owning: a row is a std::span<const Value>, a text cell
/// points at characters the caller keeps alive for the duration of the call that takes it.
using Value = std::variant<double, std::int64_t, std::string_view>;

}  // namespace hdrive::log
