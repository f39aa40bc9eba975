// Welch's power spectral density estimate (Welch, IEEE Trans. Audio Electroacoust. 15(2), 1967),
// as the report's Figure A.9 computes it (A.5: Hann window, overlapping segments):
//   segments of n samples (a power of two) starting every n - overlap samples; each has its mean
//   removed, is multiplied by the Hann window w_k = 0.5 (1 - cos(2 pi k / n)) and transformed;
//   P(f_j) = c |X_j|^2 / (fs sum w_k^2), averaged over segments, one-sided (c = 2 except at 0 and
//   fs/2, c = 1), f_j = j fs / n. Units: [x]^2 / Hz; sum_j P(f_j) fs / n is the signal's mean power
//   (Parseval, exactly so for a sine on a bin away from 0 and fs/2).
// Analysis code, not real-time: it allocates.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace hdrive::twin {

struct Spectrum {
  std::vector<double> frequency;  ///< [Hz], 0 .. fs/2
  std::vector<double> power;      ///< [x^2 / Hz]
};

/// Throws std::invalid_argument if n is not a power of two >= 8, overlap >= n, fs <= 0 or the
/// signal is shorter than one segment.
[[nodiscard]] Spectrum welch(std::span<const double> x, double fs, std::size_t n, std::size_t overlap);

}  // namespace hdrive::twin
