#include "lcokit/march/lco_analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lcokit::march {
namespace {

// Extreme of the parabola through v[i-1], v[i], v[i+1] (removes the sampling bias of a peak,
// A (1 - cos(pi f / fs)), about 6e-4 A for a 2.8 Hz cycle sampled at 256 Hz).
double RefinedExtreme(const std::vector<double>& v, std::size_t i) {
  if (i == 0 || i + 1 >= v.size()) return v[i];
  const double a = v[i - 1], b = v[i], c = v[i + 1];
  const double denom = a - 2.0 * b + c;
  if (denom == 0.0) return b;
  const double delta = 0.5 * (a - c) / denom;
  if (std::abs(delta) > 1.0) return b;
  return b - 0.25 * (a - c) * delta;
}

double HalfRange(const std::vector<double>& v, std::size_t i0, std::size_t i1) {
  if (i1 <= i0) return 0.0;
  const auto [lo, hi] = std::minmax_element(v.begin() + i0, v.begin() + i1);
  return 0.5 * (RefinedExtreme(v, hi - v.begin()) - RefinedExtreme(v, lo - v.begin()));
}

double Mean(const std::vector<double>& v, std::size_t i0, std::size_t i1) {
  if (i1 <= i0) return 0.0;
  double s = 0.0;
  for (std::size_t i = i0; i < i1; ++i) s += v[i];
  return s / static_cast<double>(i1 - i0);
}

// Upward crossings of `mean` with hysteresis `band`: times (interpolated) and sample indices.
void UpwardCrossings(const std::vector<double>& t, const std::vector<double>& x, double mean,
                     double band, std::vector<double>* times, std::vector<std::size_t>* index) {
  bool armed = false;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i - 1] - mean < -band) armed = true;
    if (armed && x[i - 1] < mean && x[i] >= mean) {
      const double f = (mean - x[i - 1]) / (x[i] - x[i - 1]);
      times->push_back(t[i - 1] + f * (t[i] - t[i - 1]));
      index->push_back(i);
      armed = false;
    }
  }
}

// Least-squares Fourier fit over [i0, i1): amplitudes |c_k|, k = 1..K at fundamental omega.
std::vector<double> HarmonicAmplitudes(const std::vector<double>& t, const std::vector<double>& x,
                                       std::size_t i0, std::size_t i1, double omega, int K) {
  const int m = static_cast<int>(i1 - i0);
  std::vector<double> result(K, 0.0);
  if (m < 2 * K + 2 || !(omega > 0.0)) return result;
  Eigen::MatrixXd a(m, 2 * K + 1);
  Eigen::VectorXd b(m);
  for (int r = 0; r < m; ++r) {
    const double tt = t[i0 + r] - t[i0];
    a(r, 0) = 1.0;
    for (int k = 1; k <= K; ++k) {
      a(r, 2 * k - 1) = std::cos(k * omega * tt);
      a(r, 2 * k) = std::sin(k * omega * tt);
    }
    b[r] = x[i0 + r];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  for (int k = 1; k <= K; ++k) result[k - 1] = std::hypot(c[2 * k - 1], c[2 * k]);
  return result;
}

std::vector<double> Slice(const std::vector<double>& v, std::size_t i0, std::size_t i1) {
  return std::vector<double>(v.begin() + i0, v.begin() + i1);
}

}  // namespace

std::string ToString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kDecaying: return "decaying";
    case Verdict::kLco: return "LCO";
    case Verdict::kDiverging: return "diverging";
    case Verdict::kUnsettled: return "unsettled";
  }
  return "?";
}

void LcoAnalysisOptions::Validate() const {
  if (!(settle_tolerance > 0.0 && settle_tolerance < 1.0)) {
    throw std::invalid_argument(fmt::format("settle_tolerance = {}: must be in (0, 1)", settle_tolerance));
  }
  if (settle_cycles < 2) throw std::invalid_argument("settle_cycles must be >= 2");
  if (!(rest_pitch > 0.0) || !(rest_plunge > 0.0)) {
    throw std::invalid_argument("rest_pitch and rest_plunge must be positive");
  }
  if (harmonics < 1 || harmonics > 20) throw std::invalid_argument("harmonics must be in 1..20");
}

namespace {
LcoAnalysis AnalyzeLcoCore(const History& hist, bool diverged, const LcoAnalysisOptions& options) {
  LcoAnalysis r;
  const std::size_t n = hist.size();
  if (n < 16) {
    r.verdict = diverged ? Verdict::kDiverging : Verdict::kUnsettled;
    r.message = fmt::format("history of {} samples is too short to analyse", n);
    return r;
  }
  r.window_end = hist.t.back();
  const double dt = hist.sample_interval();

  // Cycles from the degree of freedom that oscillates most (relative to the rest levels).
  const std::size_t half = n / 2;
  const double pitch_mean = Mean(hist.alpha, half, n);
  const double plunge_mean = Mean(hist.h, half, n);
  const bool use_pitch = HalfRange(hist.alpha, half, n) / options.rest_pitch >=
                         HalfRange(hist.h, half, n) / options.rest_plunge;
  const std::vector<double>& x = use_pitch ? hist.alpha : hist.h;
  const double mean = use_pitch ? pitch_mean : plunge_mean;
  const double band = 0.05 * (use_pitch ? options.rest_pitch : options.rest_plunge);
  std::vector<double> crossing_times;
  std::vector<std::size_t> crossing_index;
  UpwardCrossings(hist.t, x, mean, band, &crossing_times, &crossing_index);
  for (std::size_t c = 0; c + 1 < crossing_index.size(); ++c) {
    Cycle cycle;
    cycle.t_start = crossing_times[c];
    cycle.period = crossing_times[c + 1] - crossing_times[c];
    cycle.pitch_amplitude = HalfRange(hist.alpha, crossing_index[c], crossing_index[c + 1]);
    cycle.plunge_amplitude = HalfRange(hist.h, crossing_index[c], crossing_index[c + 1]);
    r.cycles.push_back(cycle);
  }
  const int num_cycles = static_cast<int>(r.cycles.size());

  // Motion in the tail: the last two periods (or the last 10 % of the record).
  const double tail_duration =
      num_cycles > 0 ? 2.0 * r.cycles.back().period : 0.1 * (hist.t.back() - hist.t.front());
  const std::size_t tail_start =
      n - std::min<std::size_t>(n - 1, static_cast<std::size_t>(tail_duration / dt) + 1);
  const bool at_rest = HalfRange(hist.alpha, tail_start, n) < options.rest_pitch &&
                       HalfRange(hist.h, tail_start, n) < options.rest_plunge;

  auto fill_window = [&](std::size_t i0, std::size_t i1) {
    r.window_start = hist.t[i0];
    r.window_end = hist.t[i1 - 1];
    r.pitch_amplitude = HalfRange(hist.alpha, i0, i1);
    r.plunge_amplitude = HalfRange(hist.h, i0, i1);
    r.pitch_rate_amplitude = HalfRange(hist.alphadot, i0, i1);
    r.plunge_rate_amplitude = HalfRange(hist.hdot, i0, i1);
    r.pitch_mean = Mean(hist.alpha, i0, i1);
    r.plunge_mean = Mean(hist.h, i0, i1);
  };

  if (diverged) {
    r.verdict = Verdict::kDiverging;
    r.message = "the response diverged";
    fill_window(tail_start, n);
    return r;
  }
  if (num_cycles < 2) {
    fill_window(tail_start, n);
    r.verdict = at_rest ? Verdict::kDecaying : Verdict::kUnsettled;
    r.message = at_rest ? "the motion dies out" : "fewer than two cycles: extend the record";
    return r;
  }
  const Cycle& last = r.cycles.back();
  const int m = std::min(5, num_cycles - 1);
  const double a_end = last.pitch_amplitude;
  const double a_ref = r.cycles[num_cycles - 1 - m].pitch_amplitude;
  r.growth_per_cycle = a_ref > 0.0 ? std::pow(a_end / a_ref, 1.0 / m) - 1.0 : 0.0;
  r.frequency_hz = 1.0 / last.period;

  // The settled window: trailing cycles whose amplitudes agree with the last one.
  int first_settled = num_cycles - 1;
  auto agrees = [&](const Cycle& c) {
    const bool pitch_ok = std::abs(c.pitch_amplitude - last.pitch_amplitude) <=
                          options.settle_tolerance * last.pitch_amplitude + 0.05 * options.rest_pitch;
    const bool plunge_ok =
        std::abs(c.plunge_amplitude - last.plunge_amplitude) <=
        options.settle_tolerance * last.plunge_amplitude + 0.05 * options.rest_plunge;
    return pitch_ok && plunge_ok;
  };
  while (first_settled > 0 && agrees(r.cycles[first_settled - 1])) --first_settled;
  const int settled = num_cycles - first_settled;
  const bool tiny = last.pitch_amplitude < options.rest_pitch &&
                    last.plunge_amplitude < options.rest_plunge;
  const bool stopped = hist.t.back() - (last.t_start + last.period) > 3.0 * last.period;

  if (at_rest || tiny || stopped) {
    r.verdict = Verdict::kDecaying;
    r.message = stopped ? "the oscillation stops" : "the motion dies out";
    fill_window(tail_start, n);
    return r;
  }
  if (settled < options.settle_cycles) {
    r.verdict = r.growth_per_cycle < 0.0 ? Verdict::kDecaying : Verdict::kUnsettled;
    if (r.growth_per_cycle < 0.0) {
      r.message = fmt::format("still decaying at the end: pitch amplitude {:+.2f} % per cycle",
                              100.0 * r.growth_per_cycle);
    } else {
      r.message = fmt::format(
          "not settled: pitch amplitude changes by {:+.2f} % per cycle over the last {} cycles; "
          "only {} of the {} cycles needed agree within {:.1f} % (extend --t-end)",
          100.0 * r.growth_per_cycle, m, settled, options.settle_cycles,
          100.0 * options.settle_tolerance);
    }
    const std::size_t i0 = crossing_index[num_cycles - 1];
    fill_window(i0, crossing_index[num_cycles]);
    return r;
  }

  // An LCO: amplitudes over the last kAmplitudeCycles cycles (the settled window may still hold
  // cycles up to settle_tolerance away from the limit), frequency, harmonics and spectra over
  // the whole settled window.
  constexpr int kAmplitudeCycles = 3;
  r.verdict = Verdict::kLco;
  r.cycles_measured = settled;
  const std::size_t i0 = crossing_index[first_settled];
  const std::size_t i1 = crossing_index[num_cycles];
  fill_window(crossing_index[num_cycles - std::min(settled, kAmplitudeCycles)], i1);
  r.window_start = hist.t[i0];
  // Frequency from the last (up to) kFrequencyCycles crossings, where the transient is least.
  constexpr int kFrequencyCycles = 10;
  const int nf = std::min(settled, kFrequencyCycles);
  r.frequency_hz = nf / (crossing_times[num_cycles] - crossing_times[num_cycles - nf]);
  const double omega = 2.0 * M_PI * r.frequency_hz;
  r.pitch_harmonics = HarmonicAmplitudes(hist.t, hist.alpha, i0, i1, omega, options.harmonics);
  r.plunge_harmonics = HarmonicAmplitudes(hist.t, hist.h, i0, i1, omega, options.harmonics);
  if (r.pitch_harmonics[0] > 0.0) {
    r.second_harmonic_ratio = options.harmonics >= 2 ? r.pitch_harmonics[1] / r.pitch_harmonics[0] : 0.0;
    r.third_harmonic_ratio = options.harmonics >= 3 ? r.pitch_harmonics[2] / r.pitch_harmonics[0] : 0.0;
  }
  r.message = fmt::format("settled LCO over {} cycles from t = {:.2f} s", settled, r.window_start);

  // Spectra over the settled window.
  const double fs = 1.0 / dt;
  const std::size_t len = i1 - i0;
  if (len >= 64) {
    WelchOptions wo;
    int seg = 1;
    while (2 * seg <= static_cast<int>(len) / 2) seg *= 2;
    wo.segment_length = seg;
    r.pitch_psd = WelchPsd(Slice(hist.alpha, i0, i1), fs, wo);
    r.plunge_psd = WelchPsd(Slice(hist.h, i0, i1), fs, wo);
    r.pitch_accel_psd = WelchPsd(Slice(hist.alphaddot, i0, i1), fs, wo);
    r.plunge_accel_psd = WelchPsd(Slice(hist.hddot, i0, i1), fs, wo);
    const double f0 = r.frequency_hz;
    r.frequency_psd_hz = FindPeak(r.pitch_psd, 0.5 * f0, 1.5 * f0).frequency_hz;
    for (int k = 1; k <= options.harmonics && (k + 0.5) * f0 < 0.5 * fs; ++k) {
      const double lo = (k - 0.4) * f0, hi = (k + 0.4) * f0;
      HarmonicPeak p;
      p.order = k;
      const SpectralPeak pitch_peak = FindPeak(r.pitch_psd, lo, hi);
      p.frequency_hz = pitch_peak.frequency_hz;
      p.pitch_psd = pitch_peak.density;
      p.plunge_psd = FindPeak(r.plunge_psd, lo, hi).density;
      p.pitch_accel_psd = FindPeak(r.pitch_accel_psd, lo, hi).density;
      p.plunge_accel_psd = FindPeak(r.plunge_accel_psd, lo, hi).density;
      r.peaks.push_back(p);
    }
  }
  return r;
}

}  // namespace

LcoAnalysis AnalyzeLco(const History& hist, bool diverged, const LcoAnalysisOptions& options) {
  options.Validate();
  LcoAnalysis r = AnalyzeLcoCore(hist, diverged, options);
  for (std::size_t k = 0; k < hist.size(); ++k) {
    r.pitch_peak = std::max(r.pitch_peak, std::abs(hist.alpha[k]));
    r.plunge_peak = std::max(r.plunge_peak, std::abs(hist.h[k]));
  }
  // Without a settled LCO there is no measurement window: the spectra of the second half of
  // the record are still what an engineer looks at (a decaying response's frequency content).
  const std::size_t n = hist.size();
  if (r.pitch_psd.frequency_hz.empty() && n >= 512) {
    const std::size_t i0 = n / 2;
    const double fs = 1.0 / hist.sample_interval();
    r.pitch_psd = WelchPsd(Slice(hist.alpha, i0, n), fs);
    r.plunge_psd = WelchPsd(Slice(hist.h, i0, n), fs);
    r.pitch_accel_psd = WelchPsd(Slice(hist.alphaddot, i0, n), fs);
    r.plunge_accel_psd = WelchPsd(Slice(hist.hddot, i0, n), fs);
  }
  return r;
}

}  // namespace lcokit::march
