// Per-sample status returned by the control hot paths instead of throwing.
#pragma once

namespace hdrive {

/// Outcome of one control sample. Ordered by severity so the worst of several can be taken.
enum class ControlStatus {
  ok = 0,             ///< normal output
  saturated = 1,      ///< output clipped at the configured current limit
  invalid_input = 2,  ///< a non-finite input: output is zero current, internal states untouched
};

/// The more severe of two statuses.
[[nodiscard]] constexpr ControlStatus worst(ControlStatus a, ControlStatus b) {
  return static_cast<int>(a) >= static_cast<int>(b) ? a : b;
}

}  // namespace hdrive
