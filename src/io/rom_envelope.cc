#include "lcokit/io/rom_envelope.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace lcokit::io {
namespace {

// k = omega b / U, 0 (not judged) without a frequency or a velocity.
double ReducedFrequency(double frequency_hz, double semichord, double velocity) {
  if (!(std::isfinite(frequency_hz) && frequency_hz > 0.0 && velocity > 0.0)) return 0.0;
  return 2.0 * M_PI * frequency_hz * semichord / velocity;
}

}  // namespace

std::string RomEnvelopeReason(const config::Case& c, const march::SimulationResult& r) {
  if (!c.aero.uses_rom()) return {};
  const double b = c.structure.semichord, u = c.flow.velocity;
  const march::LcoAnalysis& a = r.lco;
  double alpha = 0.0, plunge = 0.0;
  if (!r.failed() && a.verdict == march::Verdict::kLco) {
    alpha = std::abs(a.pitch_mean) + a.pitch_amplitude;
    plunge = (std::abs(a.plunge_mean) + a.plunge_amplitude) / b;
  } else {
    alpha = a.pitch_peak;
    plunge = a.plunge_peak / b;
  }
  return c.aero.rom->envelope.Outside(alpha, plunge, ReducedFrequency(a.frequency_hz, b, u), u);
}

std::string RomEnvelopeReason(const config::Case& c, const std::string& parameter,
                              const hb::CyclePoint& p) {
  if (!c.aero.uses_rom()) return {};
  const double b = c.structure.semichord;
  const double u = parameter == "flow.velocity" ? p.lambda : c.flow.velocity;
  const double alpha = std::abs(p.mean[1]) + p.amplitude[1];
  const double plunge = (std::abs(p.mean[0]) + p.amplitude[0]) / b;
  return c.aero.rom->envelope.Outside(alpha, plunge, ReducedFrequency(p.omega / (2.0 * M_PI), b, u),
                                      u);
}

std::vector<std::vector<std::string>> RomEnvelopeReasons(const config::Case& c,
                                                         const std::string& parameter,
                                                         const hb::BifurcationSummary& s) {
  std::vector<std::vector<std::string>> out;
  for (const hb::CycleBranch& br : s.branches) {
    std::vector<std::string>& reasons = out.emplace_back();
    for (const hb::CyclePoint& p : br.points) reasons.push_back(RomEnvelopeReason(c, parameter, p));
  }
  return out;
}

std::string RomEnvelopeNote(const config::Case& c, const march::SimulationResult& r) {
  const std::string reason = RomEnvelopeReason(c, r);
  if (reason.empty()) return {};
  return fmt::format("the run left the envelope of the ROM {}: {}", config::AeroModelLabel(c),
                     reason);
}

std::string RomEnvelopeNote(const config::Case& c, const std::string& parameter,
                            const hb::BifurcationSummary& s) {
  int outside = 0, total = 0;
  std::string first;
  for (std::size_t b = 0; b < s.branches.size(); ++b) {
    for (const hb::CyclePoint& p : s.branches[b].points) {
      ++total;
      const std::string reason = RomEnvelopeReason(c, parameter, p);
      if (reason.empty()) continue;
      if (outside++ == 0) first = fmt::format("{} = {:.6g}: {}", parameter, p.lambda, reason);
    }
  }
  if (outside == 0) return {};
  return fmt::format(
      "{} of {} cycle points are outside the envelope of the ROM {} (marked in "
      "branch.json), the first at {}",
      outside, total, config::AeroModelLabel(c), first);
}

std::string RomEnvelopeNote(const std::vector<config::Case>& cases,
                            const std::vector<march::SimulationResult>& results) {
  int outside = 0;
  std::string first;
  for (std::size_t i = 0; i < cases.size() && i < results.size(); ++i) {
    const std::string reason = RomEnvelopeReason(cases[i], results[i]);
    if (reason.empty()) continue;
    if (outside++ == 0) first = fmt::format("U = {:g} m/s: {}", cases[i].flow.velocity, reason);
  }
  if (outside == 0) return {};
  return fmt::format(
      "{} of {} velocities left the envelope of the ROM {} (marked in scan.json), "
      "the first at {}",
      outside, cases.size(), config::AeroModelLabel(cases.front()), first);
}

}  // namespace lcokit::io
