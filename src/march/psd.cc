#include "lcokit/march/psd.h"

#include <cmath>
#include <stdexcept>

#include "lcokit/core/fftw_lock.h"

namespace lcokit::march {

Spectrum WelchPsd(const std::vector<double>& signal, double sample_rate_hz,
                  const WelchOptions& options) {
  const int n = static_cast<int>(signal.size());
  int m = options.segment_length;
  if (m == 0) {
    m = 1;
    while (2 * m <= n / 2) m *= 2;
  }
  if (m < 8 || m > n) {
    throw std::invalid_argument("Welch PSD: signal of " + std::to_string(n) +
                                " samples is too short for segments of " + std::to_string(m));
  }
  if (!(options.overlap >= 0.0 && options.overlap < 1.0)) {
    throw std::invalid_argument("Welch PSD: overlap must be in [0, 1)");
  }
  const int step = std::max(1, static_cast<int>(std::lround(m * (1.0 - options.overlap))));
  std::vector<double> window(m);
  double window_power = 0.0;
  for (int i = 0; i < m; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / m);  // Periodic Hann.
    window_power += window[i] * window[i];
  }
  RealForwardFft fft(m);
  const int bins = fft.bins();
  double* in = fft.input();
  Spectrum spectrum;
  spectrum.frequency_hz.resize(bins);
  spectrum.density.assign(bins, 0.0);
  for (int k = 0; k < bins; ++k) spectrum.frequency_hz[k] = k * sample_rate_hz / m;
  for (int start = 0; start + m <= n; start += step) {
    double mean = 0.0;
    if (options.detrend_mean) {
      for (int i = 0; i < m; ++i) mean += signal[start + i];
      mean /= m;
    }
    for (int i = 0; i < m; ++i) in[i] = (signal[start + i] - mean) * window[i];
    fft.Execute();
    for (int k = 0; k < bins; ++k) spectrum.density[k] += fft.Power(k);
    ++spectrum.segments;
  }
  const double scale = 1.0 / (sample_rate_hz * window_power * spectrum.segments);
  for (int k = 0; k < bins; ++k) {
    const bool edge = (k == 0) || (m % 2 == 0 && k == bins - 1);
    spectrum.density[k] *= scale * (edge ? 1.0 : 2.0);
  }
  return spectrum;
}

SpectralPeak FindPeak(const Spectrum& s, double f_lo, double f_hi) {
  SpectralPeak peak;
  int best = -1;
  for (std::size_t k = 1; k + 1 < s.density.size(); ++k) {
    if (s.frequency_hz[k] < f_lo || s.frequency_hz[k] > f_hi) continue;
    if (best < 0 || s.density[k] > s.density[best]) best = static_cast<int>(k);
  }
  if (best < 0) return peak;
  peak.density = s.density[best];
  peak.frequency_hz = s.frequency_hz[best];
  const double y0 = s.density[best - 1], y1 = s.density[best], y2 = s.density[best + 1];
  if (y0 > 0.0 && y1 > 0.0 && y2 > 0.0) {
    const double l0 = std::log(y0), l1 = std::log(y1), l2 = std::log(y2);
    const double denom = l0 - 2.0 * l1 + l2;
    if (denom < 0.0) {
      const double delta = 0.5 * (l0 - l2) / denom;
      if (std::abs(delta) <= 1.0) peak.frequency_hz += delta * s.resolution_hz();
    }
  }
  return peak;
}

}  // namespace lcokit::march
