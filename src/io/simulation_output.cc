#include "lcokit/io/simulation_output.h"

#include <fmt/format.h>

#include "lcokit/core/atomic_file.h"
#include "lcokit/core/version.h"
#include "lcokit/io/files.h"
#include "lcokit/io/gnuplot.h"
#include "lcokit/io/rom_envelope.h"

namespace lcokit::io {

void WriteHistoryCsv(const std::filesystem::path& path, const march::History& h) {
  AtomicOutputFile file(path);
  auto& os = file.stream();
  os << "t_s,h_m,alpha_rad,hdot_m_s,alphadot_rad_s,hddot_m_s2,alphaddot_rad_s2,lift_N,moment_Nm\n";
  for (std::size_t k = 0; k < h.size(); ++k) {
    os << fmt::format("{:.6f},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n",
                      h.t[k], h.h[k], h.alpha[k], h.hdot[k], h.alphadot[k], h.hddot[k],
                      h.alphaddot[k], h.lift[k], h.moment[k]);
  }
  file.Commit();
}

void WritePsdCsv(const std::filesystem::path& path, const march::LcoAnalysis& lco) {
  AtomicOutputFile file(path);
  auto& os = file.stream();
  os << "frequency_hz,pitch_rad2_hz,plunge_m2_hz,pitch_accel_rad2_s4_hz,plunge_accel_m2_s4_hz\n";
  const auto& f = lco.pitch_psd.frequency_hz;
  for (std::size_t k = 0; k < f.size(); ++k) {
    os << fmt::format("{:.6f},{:.6e},{:.6e},{:.6e},{:.6e}\n", f[k], lco.pitch_psd.density[k],
                      lco.plunge_psd.density[k], lco.pitch_accel_psd.density[k],
                      lco.plunge_accel_psd.density[k]);
  }
  file.Commit();
}

nlohmann::json SimulationSummaryJson(const config::Case& c, const march::SimulationResult& r,
                                     const std::string& aero_label) {
  const march::LcoAnalysis& a = r.lco;
  nlohmann::json j;
  j["velocity_m_s"] = c.flow.velocity;
  j["verdict"] = march::ToString(a.verdict);
  j["message"] = a.message;
  j["pitch_amplitude_rad"] = JsonNumber(a.pitch_amplitude);
  j["plunge_amplitude_m"] = JsonNumber(a.plunge_amplitude);
  j["pitch_rate_amplitude_rad_s"] = JsonNumber(a.pitch_rate_amplitude);
  j["plunge_rate_amplitude_m_s"] = JsonNumber(a.plunge_rate_amplitude);
  j["pitch_mean_rad"] = JsonNumber(a.pitch_mean);
  j["plunge_mean_m"] = JsonNumber(a.plunge_mean);
  j["frequency_hz"] = JsonNumber(a.frequency_hz);
  j["frequency_psd_hz"] = JsonNumber(a.frequency_psd_hz);
  j["second_harmonic_ratio"] = JsonNumber(a.second_harmonic_ratio);
  j["third_harmonic_ratio"] = JsonNumber(a.third_harmonic_ratio);
  j["growth_per_cycle"] = JsonNumber(a.growth_per_cycle);
  j["window_s"] = {JsonNumber(a.window_start), JsonNumber(a.window_end)};
  j["cycles_measured"] = a.cycles_measured;
  j["cycles_total"] = a.cycles.size();
  j["pitch_harmonic_amplitudes_rad"] = a.pitch_harmonics;
  j["plunge_harmonic_amplitudes_m"] = a.plunge_harmonics;
  nlohmann::json peaks = nlohmann::json::array();
  for (const auto& p : a.peaks) {
    peaks.push_back({{"order", p.order},
                     {"frequency_hz", JsonNumber(p.frequency_hz)},
                     {"pitch_psd_rad2_hz", JsonNumber(p.pitch_psd)},
                     {"plunge_psd_m2_hz", JsonNumber(p.plunge_psd)},
                     {"pitch_accel_psd", JsonNumber(p.pitch_accel_psd)},
                     {"plunge_accel_psd", JsonNumber(p.plunge_accel_psd)}});
  }
  j["psd_peaks"] = peaks;
  j["case"] = {{"file", c.source},
               {"name", c.name},
               {"aero_model", aero_label.empty() ? config::AeroModelLabel(c) : aero_label},
               {"lift_slope_per_rad", c.aero.lift_slope},
               {"structure", structure::ToString(c.simulation.structure)},
               {"damping", structure::ToString(c.simulation.damping)},
               {"friction_moment_Nm", c.structure.friction_moment},
               {"friction_smoothing", c.structure.friction_smoothing},
               {"h0_m", c.simulation.h0},
               {"alpha0_rad", c.simulation.alpha0},
               {"t_end_s", c.simulation.t_end}};
  j["integrator"] = {{"method", march::ToString(c.simulation.integrator.method)},
                     {"termination", march::ToString(r.integration.termination)},
                     {"message", r.integration.message},
                     {"t_final_s", r.integration.t_final},
                     {"steps", r.integration.steps},
                     {"rhs_evaluations", r.integration.rhs_evaluations},
                     {"jacobian_evaluations", r.integration.jacobian_evaluations},
                     {"relative_tolerance", c.simulation.integrator.relative_tolerance},
                     {"absolute_tolerance", c.simulation.integrator.absolute_tolerance},
                     {"wall_seconds", r.integration.wall_seconds}};
  const std::string outside = RomEnvelopeReason(c, r);
  j["rom_envelope"] = outside.empty() ? nlohmann::json(nullptr) : nlohmann::json(outside);
  if (r.failed()) {  // No physical verdict: the integrator's failure.
    j["verdict"] = nullptr;
    j["failure"] = "the integrator failed: " + r.integration.message;
  }
  j["lcokit_version"] = Version();
  j["created_utc"] = UtcNow();
  return j;
}


void WriteSimulation(const std::filesystem::path& dir, const config::Case& c,
                     const march::SimulationResult& r) {
  WriteHistoryCsv(dir / "history.csv", r.history);
  if (!r.lco.pitch_psd.frequency_hz.empty()) WritePsdCsv(dir / "psd.csv", r.lco);
  WriteJson(dir / "summary.json", SimulationSummaryJson(c, r));
}

bool PlotSimulation(const std::filesystem::path& dir, const config::Case& c,
                    const march::SimulationResult& r, const std::string& aero_label) {
  const march::LcoAnalysis& a = r.lco;
  const std::string title =
      fmt::format("{}: U = {:g} m/s, {} aero, {} structure, damping {} - {}", c.name,
                  c.flow.velocity, aero_label.empty() ? config::AeroModelLabel(c) : aero_label,
                  structure::ToString(c.simulation.structure), structure::ToString(c.simulation.damping),
                  march::ToString(a.verdict));
  std::string s;
  // Figs. 5 and 6: time histories.
  s += "set output '@time_history.png@'\nset multiplot layout 2,1 title '" + title + "' noenhanced\n";
  s += fmt::format("set object 1 rect from {0},graph 0 to {1},graph 1 fc rgb '#e8f0ff' fs solid 1.0 noborder behind\n",
                   a.window_start, a.window_end);
  s += "set ylabel 'plunge h (m)'\nplot 'history.csv' skip 1 using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'h'\n";
  s += "set xlabel 'time (s)'\nset ylabel 'pitch {/Symbol a} (rad)'\n"
       "plot 'history.csv' skip 1 using 1:3 with lines lw 1.5 lc rgb '#d62728' title '{/Symbol a}'\n";
  s += "unset multiplot\nunset object 1\nunset xlabel\n";
  // Fig. 8: phase portraits, the settled window drawn over the whole record.
  s += "set output '@phase_portrait.png@'\nset multiplot layout 1,2 title '" + title + "' noenhanced\n";
  const std::string in_window =
      fmt::format("($1>={:.6f} && $1<={:.6f} ? ", a.window_start, a.window_end);
  s += "set xlabel 'h (m)'\nset ylabel 'dh/dt (m/s)'\n"
       "plot 'history.csv' skip 1 using 2:4 with lines lc rgb '#c0c0c0' title 'transient', "
       "'' skip 1 using 2:" + in_window + "$4 : 1/0) with lines lw 2 lc rgb '#1f77b4' title 'measured'\n";
  s += "set xlabel '{/Symbol a} (rad)'\nset ylabel 'd{/Symbol a}/dt (rad/s)'\n"
       "plot 'history.csv' skip 1 using 3:5 with lines lc rgb '#c0c0c0' title 'transient', "
       "'' skip 1 using 3:" + in_window + "$5 : 1/0) with lines lw 2 lc rgb '#d62728' title 'measured'\n";
  s += "unset multiplot\n";
  std::vector<std::string> outputs = {"time_history.png", "phase_portrait.png"};
  if (!a.pitch_psd.frequency_hz.empty()) {
    // Figs. 9 and 10: PSDs of displacement and acceleration.
    const double fmax = std::min(a.pitch_psd.frequency_hz.back(), 6.0 * a.frequency_hz + 1.0);
    s += fmt::format("set xrange [0:{:.3f}]\nset logscale y\nset format y '10^{{%L}}'\n", fmax);
    s += "set output '@psd_displacement.png@'\nset multiplot layout 2,1 title 'PSD of displacement, " + title + "' noenhanced\n";
    s += "set xlabel ''\nset ylabel 'h (m^2/Hz)'\nplot 'psd.csv' skip 1 using 1:3 with lines lw 1.5 lc rgb '#1f77b4' title 'plunge'\n";
    s += "set xlabel 'frequency (Hz)'\nset ylabel '{/Symbol a} (rad^2/Hz)'\nplot 'psd.csv' skip 1 using 1:2 with lines lw 1.5 lc rgb '#d62728' title 'pitch'\n";
    s += "unset multiplot\n";
    s += "set output '@psd_acceleration.png@'\nset multiplot layout 2,1 title 'PSD of acceleration, " + title + "' noenhanced\n";
    s += "set xlabel ''\nset ylabel 'd^2h/dt^2 ((m/s^2)^2/Hz)'\nplot 'psd.csv' skip 1 using 1:5 with lines lw 1.5 lc rgb '#1f77b4' title 'plunge acceleration'\n";
    s += "set xlabel 'frequency (Hz)'\nset ylabel 'd^2{/Symbol a}/dt^2 ((rad/s^2)^2/Hz)'\nplot 'psd.csv' skip 1 using 1:4 with lines lw 1.5 lc rgb '#d62728' title 'pitch acceleration'\n";
    s += "unset multiplot\n";
    outputs.push_back("psd_displacement.png");
    outputs.push_back("psd_acceleration.png");
  }
  return RunGnuplot(dir, s, outputs);
}

std::string VerdictText(const march::SimulationResult& r) {
  return r.failed() ? "failed" : march::ToString(r.lco.verdict);
}

void ReportSimulation(std::ostream& os, const config::Case& c, const march::SimulationResult& r) {
  const march::LcoAnalysis& a = r.lco;
  if (r.failed()) {
    os << fmt::format("U = {:g} m/s: FAILED: the integrator stopped at t = {:.6g} s: {} (no verdict)\n",
                      c.flow.velocity, r.integration.t_final, r.integration.message);
    return;
  }
  os << fmt::format("U = {:g} m/s, {} aero, {} structure, damping {}: {}\n", c.flow.velocity,
                    config::AeroModelLabel(c), structure::ToString(c.simulation.structure),
                    structure::ToString(c.simulation.damping),
                    march::ToString(a.verdict));
  os << "  " << a.message << "\n";
  if (a.verdict == march::Verdict::kLco) {
    os << fmt::format(
        "  pitch {:.4f} rad ({:.2f} deg), plunge {:.4f} m, pitch rate {:.3f} rad/s, plunge rate "
        "{:.3f} m/s\n  frequency {:.3f} Hz (PSD peak {:.3f} Hz), 2nd/1st harmonic of pitch {:.3f}\n",
        a.pitch_amplitude, a.pitch_amplitude * 180.0 / M_PI, a.plunge_amplitude,
        a.pitch_rate_amplitude, a.plunge_rate_amplitude, a.frequency_hz, a.frequency_psd_hz,
        a.second_harmonic_ratio);
  }
}

}  // namespace lcokit::io
