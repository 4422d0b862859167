#include "lcokit/io/scan_output.h"

#include <fmt/format.h>

#include "lcokit/core/atomic_file.h"
#include "lcokit/io/files.h"
#include "lcokit/io/gnuplot.h"
#include "lcokit/io/simulation_output.h"

namespace lcokit::io {

void WriteScan(const OutputFolder& out, const std::vector<config::Case>& cases,
               const std::vector<march::SimulationResult>& results) {
  const int n = static_cast<int>(cases.size());
  AtomicOutputFile csv(out / "scan.csv");
  csv.stream() << "velocity_m_s,verdict,pitch_amplitude_rad,plunge_amplitude_m,"
                  "pitch_rate_amplitude_rad_s,plunge_rate_amplitude_m_s,frequency_hz,"
                  "second_harmonic_ratio,pitch_mean_rad,cycles_measured,growth_per_cycle,"
                  "wall_seconds\n";
  nlohmann::json points = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const auto& a = results[i].lco;
    csv.stream() << fmt::format("{:.6g},{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{},{:.4g},{:.4g}\n",
                                cases[i].flow.velocity, VerdictText(results[i]),
                                a.pitch_amplitude, a.plunge_amplitude, a.pitch_rate_amplitude,
                                a.plunge_rate_amplitude, a.frequency_hz, a.second_harmonic_ratio,
                                a.pitch_mean, a.cycles_measured, a.growth_per_cycle,
                                results[i].integration.wall_seconds);
    points.push_back(SimulationSummaryJson(cases[i], results[i]));
  }
  csv.Commit();
  WriteJson(out / "scan.json", nlohmann::json{{"points", points}});

}

void ReportScan(std::ostream& os, const std::vector<config::Case>& cases,
                const std::vector<march::SimulationResult>& results) {
  const int n = static_cast<int>(cases.size());
  // Table on stdout.
  os << fmt::format("{:>8}  {:<10} {:>10} {:>10} {:>9}  {}\n", "U (m/s)", "verdict",
                           "pitch(rad)", "plunge(m)", "freq(Hz)", "note");
  for (int i = 0; i < n; ++i) {
    const auto& a = results[i].lco;
    const bool lco = a.verdict == march::Verdict::kLco;
    os << fmt::format("{:>8.3g}  {:<10} {:>10} {:>10} {:>9}  {}\n", cases[i].flow.velocity,
                             VerdictText(results[i]),
                             lco ? fmt::format("{:.4f}", a.pitch_amplitude) : "-",
                             lco ? fmt::format("{:.4f}", a.plunge_amplitude) : "-",
                             lco ? fmt::format("{:.3f}", a.frequency_hz) : "-",
                             lco ? "" : results[i].failed() ? results[i].integration.message : a.message);
  }
}

void PlotScan(const OutputFolder& out, const config::Case& base, const std::vector<double>& velocities,
              const std::vector<march::SimulationResult>& results) {
    const std::string title = fmt::format(
        "{}: time-marched scan, {} aero, {} structure, damping {}, release h0 = {:g} m, alpha0 = {:g} rad",
        base.name, config::AeroModelLabel(base), structure::ToString(base.simulation.structure),
        structure::ToString(base.simulation.damping),
        base.simulation.h0, base.simulation.alpha0);
    auto lco_only = [](int column) {
      return fmt::format("(strcol(2) eq 'LCO' ? ${} : 1/0)", column);
    };
    std::string s = "set output '@scan.png@'\nset multiplot layout 3,1 title '" + title + "' noenhanced\n";
    s += fmt::format("set key top left\nset xlabel ''\nset xrange [{}:{}]\n", velocities.front(),
                     velocities.back() > velocities.front() ? velocities.back() : velocities.front() + 1.0);
    bool any_lco = false, any_other = false;
    for (const auto& r : results) (r.lco.verdict == march::Verdict::kLco ? any_lco : any_other) = true;
    // gnuplot refuses a plot whose points are all undefined: draw only the series that exist.
    auto panel = [&](const std::string& ylabel, int column, const char* color, bool other) {
      std::vector<std::string> series;
      if (any_lco) {
        series.push_back(fmt::format("'scan.csv' skip 1 using 1:{} with linespoints pt 7 lc rgb '{}' title 'LCO'",
                                     lco_only(column), color));
      }
      if (other && any_other) {
        series.push_back("'scan.csv' skip 1 using 1:(strcol(2) eq 'LCO' ? 1/0 : 0) with points pt 6 "
                         "lc rgb '#555555' title 'no LCO (decaying / unsettled / diverging)'");
      }
      if (series.empty()) series.push_back("0 with lines lc rgb '#555555' title 'no LCO found'");
      std::string line = "set ylabel '" + ylabel + "'\nplot ";
      for (std::size_t i = 0; i < series.size(); ++i) line += (i ? ", " : "") + series[i];
      return line + "\n";
    };
    s += panel("pitch amplitude (rad)", 3, "#d62728", true);
    s += panel("plunge amplitude (m)", 4, "#1f77b4", true);
    s += "set xlabel 'velocity (m/s)'\n";
    s += panel("frequency (Hz)", 7, "#2ca02c", false);
    s += "unset multiplot\n";
    RunGnuplot(out.path(), s, {"scan.png"});
  }

}  // namespace lcokit::io
