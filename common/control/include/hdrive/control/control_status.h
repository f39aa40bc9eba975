// Per-sample status returned by the control hot paths instead of throwing.
#pragma once

namespace hdrive {

/// Outcome of one control sample. Ordered by severity so the worst of several can be taken.
enum class ControlStatus {
  ok = 0,             ///< normal output
  saturated = 1,      ///< output clipped at the configured current limit
  invalid_input = 2,  ///< a non-finite input: output is zero current, internal states untouched
  outside_domain = 3,  ///< a finite state where the law is not defined (chained_form.h): zero output
  near_singular = 4,   ///< a finite state near a singularity of a decoupling matrix (tilt_io_law.h): zero output
};

/// The more severe of two statuses.
[[nodiscard]] constexpr ControlStatus worst(ControlStatus a, ControlStatus b) {
  return static_cast<int>(a) >= static_cast<int>(b) ? a : b;
}

/// A one-line explanation of a status for fault reasons and error messages.
[[nodiscard]] constexpr const char* describe(ControlStatus s) {
  switch (s) {
    case ControlStatus::ok: return "ok";
    case ControlStatus::saturated: return "output clipped at the current limit";
    case ControlStatus::invalid_input: return "non-finite input";
    case ControlStatus::outside_domain:
      return "state outside the chained form's domain (|theta - 2 pi n| > theta_max: x2 = tan theta and the "
             "feedback's 1/cos theta are not defined or too large there)";
    case ControlStatus::near_singular:
      return "state near the tilt-aware law's singularity (|phi| > phi_max, or |Y1 - Y2| > 2 D: the decoupling "
             "matrix's determinant -2 D k_m^3 cos(phi) / det(S) vanishes at cos phi = 0)";
  }
  return "unknown status";
}

}  // namespace hdrive
