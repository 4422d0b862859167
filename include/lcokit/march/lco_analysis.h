// LCO measurement from a response history, the way the seed paper reports it: amplitude as
// half peak-to-peak of pitch, plunge and their rates once the transient has died out, the
// frequency from zero crossings and from the PSD peak, the PSD of displacement and acceleration
// with its higher-harmonic peaks (seed Figs. 9-10), and a verdict.
//
// Cycles are delimited by upward crossings of the mean (with a small hysteresis band so that
// noise does not count). The transient ends at the first cycle from which every cycle's pitch
// and plunge amplitudes stay within `settle_tolerance` of the last cycle's; an LCO needs at
// least `settle_cycles` such cycles.
#pragma once

#include <string>
#include <vector>

#include "lcokit/march/history.h"
#include "lcokit/march/psd.h"

namespace lcokit::march {

enum class Verdict {
  kDecaying,   // Motion dies out (or is still decreasing at the end of the record).
  kLco,        // Settled periodic oscillation.
  kDiverging,  // Left the valid region / integrator blew up.
  kUnsettled,  // Neither: still growing or too few cycles; a longer record is needed.
};
std::string ToString(Verdict verdict);

struct LcoAnalysisOptions {
  double settle_tolerance = 0.01;  // Relative spread of cycle amplitudes in the settled window.
  int settle_cycles = 6;           // Settled cycles needed for an LCO verdict.
  double rest_pitch = 1e-3;        // rad: pitch amplitude below which the section is at rest.
  double rest_plunge = 1e-4;       // m: plunge amplitude below which the section is at rest.
  int harmonics = 5;               // Harmonics fitted and searched in the PSD.
  void Validate() const;
};

struct Cycle {
  double t_start = 0.0;           // Upward mean crossing, s (interpolated).
  double period = 0.0;            // s.
  double pitch_amplitude = 0.0;   // Half peak-to-peak in the cycle, rad.
  double plunge_amplitude = 0.0;  // m.
};

struct HarmonicPeak {
  int order = 0;               // 1 = fundamental.
  double frequency_hz = 0.0;   // Interpolated peak of the pitch PSD near order x f.
  double pitch_psd = 0.0;      // rad^2/Hz.
  double plunge_psd = 0.0;     // m^2/Hz.
  double pitch_accel_psd = 0.0;   // (rad/s^2)^2/Hz.
  double plunge_accel_psd = 0.0;  // (m/s^2)^2/Hz.
};

struct LcoAnalysis {
  Verdict verdict = Verdict::kUnsettled;
  std::string message;
  double window_start = 0.0;  // s: measurements use [window_start, window_end].
  double window_end = 0.0;
  int cycles_measured = 0;
  double pitch_amplitude = 0.0;        // rad, half peak-to-peak.
  double plunge_amplitude = 0.0;       // m.
  double pitch_rate_amplitude = 0.0;   // rad/s.
  double plunge_rate_amplitude = 0.0;  // m/s.
  double pitch_mean = 0.0;             // rad.
  double plunge_mean = 0.0;            // m.
  double frequency_hz = 0.0;           // From zero crossings.
  double frequency_psd_hz = 0.0;       // From the pitch PSD peak.
  double growth_per_cycle = 0.0;       // Relative pitch-amplitude change per cycle at the end.
  // The largest |alpha| (rad) and |h| (m) of the whole record, the release included (what a
  // response without a settled LCO reached; kept when a scan drops the histories).
  double pitch_peak = 0.0, plunge_peak = 0.0;
  std::vector<double> pitch_harmonics;   // |c_k| of pitch, k = 1..harmonics (rad).
  std::vector<double> plunge_harmonics;  // m.
  double second_harmonic_ratio = 0.0;    // |c_2| / |c_1| of pitch.
  double third_harmonic_ratio = 0.0;     // |c_3| / |c_1| of pitch.
  std::vector<HarmonicPeak> peaks;
  std::vector<Cycle> cycles;             // Every complete cycle of the record.
  Spectrum pitch_psd, plunge_psd, pitch_accel_psd, plunge_accel_psd;
};

// `diverged`: the integrator stopped because the system diverged. For an LCO the spectra are
// those of the settled window; otherwise (if the record has 512 samples or more) those of its
// second half, for the plots, with no peaks or PSD frequency reported.
LcoAnalysis AnalyzeLco(const History& history, bool diverged,
                       const LcoAnalysisOptions& options = {});

}  // namespace lcokit::march
