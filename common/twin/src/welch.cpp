#include "hdrive/twin/welch.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace hdrive::twin {

namespace {

/// In-place iterative radix-2 FFT (Cooley-Tukey), size a power of two.
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * std::numbers::pi / static_cast<double>(len);
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> w = std::polar(1.0, angle * static_cast<double>(k));
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

}  // namespace

Spectrum welch(std::span<const double> x, double fs, std::size_t n, std::size_t overlap) {
  if (n < 8 || (n & (n - 1)) != 0) throw std::invalid_argument("welch: segment length must be a power of two >= 8");
  if (overlap >= n) throw std::invalid_argument("welch: overlap must be shorter than a segment");
  if (!(fs > 0.0)) throw std::invalid_argument("welch: sample rate must be > 0");
  if (x.size() < n) throw std::invalid_argument("welch: signal shorter than one segment");
  std::vector<double> w(n);
  double w2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    w[k] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n)));
    w2 += w[k] * w[k];
  }
  Spectrum s;
  const std::size_t bins = n / 2 + 1;
  s.frequency.resize(bins);
  s.power.assign(bins, 0.0);
  for (std::size_t j = 0; j < bins; ++j) s.frequency[j] = static_cast<double>(j) * fs / static_cast<double>(n);
  std::vector<std::complex<double>> buf(n);
  std::size_t segments = 0;
  for (std::size_t start = 0; start + n <= x.size(); start += n - overlap) {
    double mean = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += x[start + k];
    mean /= static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) buf[k] = (x[start + k] - mean) * w[k];
    fft(buf);
    for (std::size_t j = 0; j < bins; ++j) {
      const double c = (j == 0 || j == n / 2) ? 1.0 : 2.0;
      s.power[j] += c * std::norm(buf[j]) / (fs * w2);
    }
    ++segments;
  }
  for (double& p : s.power) p /= static_cast<double>(segments);
  return s;
}

}  // namespace hdrive::twin
