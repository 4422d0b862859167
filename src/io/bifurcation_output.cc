#include "lcokit/io/bifurcation_output.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "lcokit/core/atomic_file.h"
#include "lcokit/io/files.h"
#include "lcokit/io/gnuplot.h"
#include "lcokit/io/rom_envelope.h"

namespace lcokit::io {
namespace {

int MaxHarmonics(const std::vector<hb::CycleBranch>& branches) {
  int h = 0;
  for (const auto& b : branches) h = std::max(h, b.harmonics);
  return h;
}

// `outside`: why the point is outside the envelope of the case's ROM, or empty.
nlohmann::json PointJson(const hb::CyclePoint& p, const std::string& outside) {
  std::vector<std::array<double, 2>> multipliers;
  for (int i = 0; i < p.floquet.multipliers.size(); ++i)
    multipliers.push_back({p.floquet.multipliers[i].real(), p.floquet.multipliers[i].imag()});
  return {{"parameter", p.lambda},
          {"frequency_hz", p.omega / (2 * M_PI)},
          {"pitch_amplitude_rad", p.amplitude[1]},
          {"plunge_amplitude_m", p.amplitude[0]},
          {"pitch_rate_amplitude_rad_s", p.amplitude[3]},
          {"plunge_rate_amplitude_m_s", p.amplitude[2]},
          {"pitch_mean_rad", p.mean[1]},
          {"plunge_mean_m", p.mean[0]},
          {"stable", p.floquet.stable},
          {"max_floquet_modulus", p.floquet.max_modulus},
          {"floquet_multipliers", multipliers},
          {"truncation", p.truncation},
          {"outside_envelope",
           outside.empty() ? nlohmann::json(nullptr) : nlohmann::json(outside)}};
}

void WriteBranchCsv(const OutputFolder& out, const BifurcationLabels& l,
                    const std::vector<hb::CycleBranch>& branches) {
  AtomicOutputFile csv(out / "branch.csv");
  const int hmax = MaxHarmonics(branches);
  csv.stream() << "branch," << l.parameter
               << ",frequency_hz,pitch_amplitude_rad,plunge_amplitude_m,pitch_rate_amplitude_rad_s,"
                  "plunge_rate_amplitude_m_s,pitch_mean_rad,plunge_mean_m,stable,max_floquet_modulus,"
                  "truncation";
  for (int k = 1; k <= hmax; ++k) csv.stream() << ",pitch_h" << k << "_rad";
  for (int k = 1; k <= hmax; ++k) csv.stream() << ",plunge_h" << k << "_m";
  csv.stream() << "\n";
  for (int b = 0; b < static_cast<int>(branches.size()); ++b) {
    const auto& br = branches[b];
    for (const auto& p : br.points) {
      csv.stream() << fmt::format(
          "{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.8g},{:.8g},{},{:.8g},{:.3e}", b,
          p.lambda, p.omega / (2 * M_PI), p.amplitude[1], p.amplitude[0], p.amplitude[3],
          p.amplitude[2], p.mean[1], p.mean[0], p.floquet.stable ? 1 : 0, p.floquet.max_modulus,
          p.truncation);
      for (int k = 1; k <= hmax; ++k)
        csv.stream() << "," << (k <= br.harmonics ? fmt::format("{:.6e}", p.harmonic(1, k - 1)) : "");
      for (int k = 1; k <= hmax; ++k)
        csv.stream() << "," << (k <= br.harmonics ? fmt::format("{:.6e}", p.harmonic(0, k - 1)) : "");
      csv.stream() << "\n";
    }
  }
  csv.Commit();
}

}  // namespace

void WriteBifurcation(const OutputFolder& out, const config::Case& c, const BifurcationLabels& l,
                      const hb::BifurcationSummary& s) {
  WriteBranchCsv(out, l, s.branches);
  const std::vector<std::vector<std::string>> outside = RomEnvelopeReasons(c, l.parameter, s);
  nlohmann::json jbranches = nlohmann::json::array();
  std::vector<nlohmann::json> hopf_list, fold_list, other_list;
  for (int b = 0; b < static_cast<int>(s.branches.size()); ++b) {
    const auto& br = s.branches[b];
    nlohmann::json pts = nlohmann::json::array();
    for (std::size_t i = 0; i < br.points.size(); ++i)
      pts.push_back(PointJson(br.points[i], outside[b][i]));
    nlohmann::json special = nlohmann::json::array();
    for (const auto& sp : br.special) {
      nlohmann::json js = {{"type", sp.type},
                           {"parameter", sp.lambda},
                           {"frequency_hz", sp.frequency_hz},
                           {"pitch_amplitude_rad", sp.amplitude},
                           {"located", sp.located},
                           {"branch", b},
                           {"multiplier", {sp.multiplier.real(), sp.multiplier.imag()}}};
      special.push_back(js);
      if (sp.type == "fold") {
        fold_list.push_back(js);
      } else if (sp.type != "hopf") {
        other_list.push_back(js);
      }
    }
    jbranches.push_back({{"origin", br.origin},
                         {"ok", br.ok},
                         {"harmonics", br.harmonics},
                         {"time_samples", br.time_samples},
                         {"max_truncation_estimate", br.max_truncation},
                         {"max_aliasing_residual", br.max_aliasing_residual},
                         {"newton_iterations", br.newton_iterations},
                         {"rejected_steps", br.rejected_steps},
                         {"messages", br.messages},
                         {"special_points", special},
                         {"points", pts}});
  }
  const hb::EquilibriumBranch& eq = s.equilibria;
  AtomicOutputFile eq_csv(out / "equilibria.csv");
  eq_csv.stream() << l.parameter << ",stable,max_real_part\n";
  for (const auto& p : eq.points)
    eq_csv.stream() << fmt::format("{:.10g},{},{:.6e}\n", p.lambda, p.stable ? 1 : 0, p.max_real_part);
  eq_csv.Commit();
  for (const auto& h : eq.hopf)
    hopf_list.push_back({{"parameter", h.lambda}, {"frequency_hz", h.omega / (2 * M_PI)}, {"located", h.located}});
  nlohmann::json jchecks = nlohmann::json::array();
  for (const auto& k : s.checks) {
    jchecks.push_back({{"parameter", k.lambda}, {"verdict", k.verdict},
                       {"hb_pitch_amplitude_rad", k.hb_pitch}, {"march_pitch_amplitude_rad", k.march_pitch},
                       {"hb_plunge_amplitude_m", k.hb_plunge}, {"march_plunge_amplitude_m", k.march_plunge},
                       {"hb_frequency_hz", k.hb_frequency_hz}, {"march_frequency_hz", k.march_frequency_hz}});
  }
  nlohmann::json divergence = nlohmann::json::array();
  for (const auto& d : eq.divergence) divergence.push_back({{"parameter", d.lambda}, {"located", d.located}});
  nlohmann::json rom = nullptr;
  if (c.aero.uses_rom()) {
    int n = 0, n_outside = 0;
    for (const auto& reasons : outside) {
      n += static_cast<int>(reasons.size());
      n_outside += static_cast<int>(std::count_if(reasons.begin(), reasons.end(),
                                                  [](const std::string& r) { return !r.empty(); }));
    }
    rom = {{"file", c.aero.rom_path.string()},
           {"cycle_points", n},
           {"points_outside_envelope", n_outside}};
  }
  nlohmann::json case_values = nlohmann::json::object();
  for (const auto& [key, value] : config::ResolvedValues(c)) case_values[key] = value;
  WriteJson(out / "branch.json",
            {{"parameter", l.parameter},
             {"range", {l.from, l.to}},
             {"case", c.source},
             {"aero_model", config::AeroModelLabel(c)},
             {"structure", structure::ToString(c.simulation.structure)},
             {"damping", structure::ToString(c.simulation.damping)},
             {"rom", rom},
             {"hopf", hopf_list},
             {"static_divergence", divergence},
             {"folds", fold_list},
             {"other_bifurcations", other_list},
             {"equilibrium_stable_everywhere", s.equilibrium_stable_everywhere()},
             {"equilibrium_continuation",
              continuation::ToString(eq.summary.termination) + ": " + eq.summary.message},
             {"seeds", s.seed_log},
             {"branches", jbranches},
             {"marching_checks", jchecks},
             {"study", {{"harmonics", l.study.harmonics},
                        {"samples", l.study.time_samples},
                        {"check_marching", l.study.check_marching},
                        {"seeds", l.study.seeds},
                        {"seed_h0", l.study.seed_h0},
                        {"seed_alpha0", l.study.seed_alpha0},
                        {"seed_t_end", l.study.seed_t_end},
                        {"max_amplitude", l.study.max_amplitude}}},
             {"case_values", case_values},
             {"solver", {{"all_branches_complete", s.complete},
                         {"seconds_equilibria", s.seconds_equilibria},
                         {"seconds_cycles", s.seconds_cycles},
                         {"seconds_seed_marching", s.seconds_seed_marching},
                         {"seconds_total", s.seconds_total}}}});
}

void ReportBifurcation(std::ostream& os, const config::Case& c, const BifurcationLabels& l,
                       const hb::BifurcationSummary& s) {
  const hb::EquilibriumBranch& eq = s.equilibria;
  os << fmt::format("{} on [{:g}, {:g}], {} aero, {} structure, damping {}\n", l.parameter, l.from,
                    l.to, config::AeroModelLabel(c), structure::ToString(c.simulation.structure),
                    structure::ToString(c.simulation.damping));
  os << fmt::format("  equilibrium: {} ({} points); Hopf points: {}\n",
                    s.equilibrium_stable_everywhere() ? "stable over the whole range" : "loses stability",
                    eq.points.size(), eq.hopf.size());
  for (const auto& h : eq.hopf)
    os << fmt::format("    Hopf at {:.6g}, {:.4f} Hz{}\n", h.lambda, h.omega / (2 * M_PI),
                      h.located ? "" : " (not located precisely)");
  for (const auto& d : eq.divergence)
    os << fmt::format("    static divergence (real eigenvalue through 0) at {:.6g}{}\n", d.lambda,
                      d.located ? "" : " (not located precisely)");
  for (const auto& line : s.seed_log) os << "  seed: " << line << "\n";
  for (int b = 0; b < static_cast<int>(s.branches.size()); ++b) {
    const auto& br = s.branches[b];
    os << fmt::format("  branch {} from {}: {} points, H = {}, N = {}, truncation <= {:.1e}{}\n", b,
                      br.origin, br.points.size(), br.harmonics, br.time_samples,
                      br.max_truncation, br.ok ? "" : "  ** INCOMPLETE **");
    for (const auto& m : br.messages) os << "    " << m << "\n";
    for (const auto& sp : br.special)
      os << fmt::format("    {} at {:.6g}: {:.4f} Hz, pitch amplitude {:.4f} rad{}\n", sp.type,
                        sp.lambda, sp.frequency_hz, sp.amplitude, sp.located ? "" : " (bracketed)");
  }
  if (!s.checks.empty()) {
    os << "  time-marching checks (from the harmonic-balance orbit, until perturbations fall by 1e-4):\n";
    for (const auto& k : s.checks)
      os << fmt::format("    {:.4g}: {}: pitch {:.5f} vs {:.5f} ({:+.2e}), plunge {:.5f} vs {:.5f} "
                        "({:+.2e}), f {:.4f} vs {:.4f} Hz ({:+.2e})\n",
                        k.lambda, k.verdict, k.hb_pitch, k.march_pitch, k.hb_pitch / k.march_pitch - 1,
                        k.hb_plunge, k.march_plunge, k.hb_plunge / k.march_plunge - 1,
                        k.hb_frequency_hz, k.march_frequency_hz,
                        k.hb_frequency_hz / k.march_frequency_hz - 1);
  }
  os << fmt::format("  time: {:.3f} s total (equilibria {:.3f} s, cycles {:.3f} s, seed marching {:.3f} s)\n",
                    s.seconds_total, s.seconds_equilibria, s.seconds_cycles, s.seconds_seed_marching);
  if (!s.complete) os << "  WARNING: a branch was lost (see the messages above)\n";
}

void PlotBifurcation(const OutputFolder& out, const config::Case& c, const BifurcationLabels& l,
                     const hb::BifurcationSummary& summary) {
  const std::filesystem::path& dir = out.path();
  const std::string& parameter = l.parameter;
  const std::vector<hb::CycleBranch>& branches = summary.branches;
  const hb::EquilibriumBranch& eq = summary.equilibria;
  // Plot data: one block per run of equal stability (blank lines break the curves), the point
  // where stability changes repeated so that the curves join; column 6 marks the points outside
  // the envelope of the case's ROM.
  const std::vector<std::vector<std::string>> outside = RomEnvelopeReasons(c, parameter, summary);
  bool any_outside = false;
  {
    AtomicOutputFile data(dir / "branch_plot.dat");
    auto& os = data.stream();
    os << "# parameter pitch_amplitude plunge_amplitude frequency_hz stable outside_rom_envelope\n";
    for (std::size_t bi = 0; bi < branches.size(); ++bi) {
      const auto& b = branches[bi];
      for (std::size_t i = 0; i < b.points.size(); ++i) {
        const auto& p = b.points[i];
        const int out_flag = outside[bi][i].empty() ? 0 : 1;
        any_outside = any_outside || out_flag == 1;
        if (i > 0 && p.floquet.stable != b.points[i - 1].floquet.stable) {
          const auto& q = b.points[i - 1];
          os << fmt::format("{} {} {} {} {} {}\n\n", p.lambda, p.amplitude[1], p.amplitude[0],
                            p.omega / (2 * M_PI), q.floquet.stable ? 1 : 0, out_flag);
        }
        os << fmt::format("{} {} {} {} {} {}\n", p.lambda, p.amplitude[1], p.amplitude[0],
                          p.omega / (2 * M_PI), p.floquet.stable ? 1 : 0, out_flag);
      }
      os << "\n\n";
    }
    data.Commit();
    AtomicOutputFile special(dir / "branch_special.dat");
    special.stream() << "# parameter pitch_amplitude plunge_amplitude frequency_hz type\n";
    for (const auto& b : branches) {
      for (const auto& s : b.special) {
        // Plunge amplitude at the special point: interpolated along the branch.
        double plunge = 0.0, best = 1e300;
        for (const auto& p : b.points) {
          const double d = std::abs(p.lambda - s.lambda) + std::abs(p.amplitude[1] - s.amplitude);
          if (d < best) {
            best = d;
            plunge = p.amplitude[0];
          }
        }
        special.stream() << fmt::format("{} {} {} {} {}\n", s.lambda, s.amplitude, s.type == "hopf" ? 0.0 : plunge,
                                        s.frequency_hz, s.type);
      }
    }
    special.Commit();
    AtomicOutputFile eqd(dir / "equilibria_plot.dat");
    for (const auto& p : eq.points) eqd.stream() << fmt::format("{} 0 {}\n", p.lambda, p.stable ? 1 : 0);
    eqd.Commit();
  }
  std::string axis = parameter;
  for (const auto& k : config::Schema()) {
    if (k.key == parameter && !k.unit.empty() && k.unit != "-") axis = parameter + " (" + k.unit + ")";
  }
  if (parameter == "flow.velocity") axis = "flow velocity U (m/s)";
  const std::string title = fmt::format("{}: harmonic balance + continuation, {} aero, {} structure, damping {}",
                                        c.name, config::AeroModelLabel(c),
                                        structure::ToString(c.simulation.structure),
                                        structure::ToString(c.simulation.damping));
  double lo = 1e300, hi = -1e300;
  for (const auto& b : branches) {
    for (const auto& p : b.points) {
      lo = std::min(lo, p.lambda);
      hi = std::max(hi, p.lambda);
    }
  }
  for (const auto& p : eq.points) {
    lo = std::min(lo, p.lambda);
    hi = std::max(hi, p.lambda);
  }
  std::string s = "set datafile separator whitespace\nset key top left\n";
  if (hi > lo) s += fmt::format("set xrange [{}:{}]\n", lo, hi);
  auto panel = [&](const std::string& ylabel, int column, const char* color, bool equilibrium) {
    std::string p = "set ylabel '" + ylabel + "'\nplot ";
    p += fmt::format("'branch_plot.dat' using 1:($5==1?${0}:1/0) with lines lw 2.5 lc rgb '{1}' title 'stable LCO', "
                     "'' using 1:($5==0?${0}:1/0) with lines lw 1.5 dt 2 lc rgb '{1}' title 'unstable LCO'",
                     column, color);
    if (any_outside) {
      p += fmt::format(", 'branch_plot.dat' using 1:($6==1?${0}:1/0) with points pt 6 ps 1.4 lw 1.5 "
                       "lc rgb 'black' title 'outside the ROM envelope'",
                       column);
    }
    if (equilibrium) {
      p += ", 'equilibria_plot.dat' using 1:($3==1?0:1/0) with lines lw 2 lc rgb '#444444' title 'stable equilibrium', "
           "'' using 1:($3==0?0:1/0) with lines lw 1.5 dt 2 lc rgb '#444444' title 'unstable equilibrium'";
    }
    p += fmt::format(", 'branch_special.dat' using 1:{0}:5 with labels point pt 7 ps 1.3 lc rgb 'black' offset 1.2,0.8 "
                     "font ',9' notitle",
                     column);
    return p + "\n";
  };
  s += "set output '@bifurcation.png@'\nset multiplot layout 2,1 title '" + title + "' noenhanced\n";
  s += "set xlabel ''\n" + panel("pitch amplitude (rad)", 2, "#d62728", true);
  s += "set xlabel '" + axis + "'\n" + panel("plunge amplitude (m)", 3, "#1f77b4", true);
  s += "unset multiplot\n";
  s += "set output '@frequency.png@'\nset title '" + title + "' noenhanced\nset xlabel '" + axis + "'\n";
  s += panel("LCO frequency (Hz)", 4, "#2ca02c", false);
  RunGnuplot(dir, s, {"bifurcation.png", "frequency.png"});
}

}  // namespace lcokit::io
