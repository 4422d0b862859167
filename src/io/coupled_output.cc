#include "lcokit/io/coupled_output.h"

#include <fmt/format.h>

#include <algorithm>

#include "lcokit/config/setup.h"
#include "lcokit/core/atomic_file.h"
#include "lcokit/io/files.h"
#include "lcokit/io/gnuplot.h"
#include "lcokit/io/simulation_output.h"

namespace lcokit::io {
namespace {

// How the summary and the plots name the flow.
std::string FlowLabel(const config::Case& c, const CoupledLabels& l) {
  return config::IsAnalyticFlowModel(l.model) ? config::AeroModelLabel(c)
                                              : config::CfdFlowLabel(l.model);
}

}  // namespace

void WriteCouplingCsv(const std::filesystem::path& path, const march::History& h,
                      const march::CouplingLog& log) {
  AtomicOutputFile file(path);
  auto& os = file.stream();
  os << "t_s,subiterations,first_residual,residual,converged,inner_iterations,inner_converged,cl,"
        "cd,cm\n";
  for (size_t k = 0; k < log.size(); ++k)
    os << fmt::format("{:.6f},{},{:.4e},{:.4e},{},{},{},{:.8g},{:.8g},{:.8g}\n", h.t[k + 1],
                      log.subiterations[k], log.first_residual[k], log.residual[k],
                      log.converged[k], log.inner_iterations[k], log.inner_converged[k], log.cl[k],
                      log.cd[k], log.cm[k]);
  file.Commit();
}

void WriteCoupledRecord(const OutputFolder& out, const march::History& h,
                        const march::CouplingLog& log) {
  WriteHistoryCsv(out / "history.csv", h);
  WriteCouplingCsv(out / "coupling.csv", h, log);
}

void WriteCoupled(const OutputFolder& out, const config::Case& c, const CoupledLabels& l,
                  const march::CoupledRunSummary& s) {
  WriteCoupledRecord(out, s.result.history, s.log);
  const march::SimulationResult& result = s.result;
  nlohmann::json j = SimulationSummaryJson(c, result, FlowLabel(c, l));
  // The flow solver's loads: no ROM in the loop (whatever the case's aero.model).
  if (!config::IsAnalyticFlowModel(l.model)) j["rom_envelope"] = nullptr;
  j["integrator"]["method"] = "partitioned BDF2 (strong coupling, Aitken relaxation)";
  j["integrator"]["time_step_s"] = l.dt;
  const double nsteps = std::max<double>(1.0, s.log.size());
  j["coupling"] = {{"flow", l.flow},
                   {"time_step_s", l.dt},
                   {"steps", s.log.size()},
                   {"tolerance", l.tolerance},
                   {"subiterations_mean", s.subiterations_total / nsteps},
                   {"subiterations_max", s.subiterations_max},
                   {"steps_not_converged", s.steps_not_converged},
                   {"residual_max", s.residual_max},
                   {"inner_iterations_mean", s.inner_total / nsteps},
                   {"steps_inner_not_converged", s.steps_inner_not_converged}};
  const double accounted = s.flow_seconds + s.grid_seconds + s.structure_seconds;
  j["timing"] = {{"wall_seconds_this_run", s.wall_seconds},
                 {"flow_seconds", s.flow_seconds},
                 {"grid_motion_seconds", s.grid_seconds},
                 {"structure_seconds", s.structure_seconds},
                 {"other_seconds", std::max(0.0, s.wall_seconds - accounted)},
                 {"note", "wall time of this process (a resumed run: since the resume)"}};
  if (!result.lco.pitch_psd.frequency_hz.empty()) WritePsdCsv(out / "psd.csv", result.lco);
  WriteJson(out / "summary.json", j);
}

void PlotCoupled(const OutputFolder& out, const config::Case& c, const CoupledLabels& l,
                 const march::CoupledRunSummary& s) {
  PlotSimulation(out.path(), c, s.result, FlowLabel(c, l));
  const std::string script = fmt::format(
      "set datafile separator ','\nset terminal pngcairo size 1200,800 enhanced font 'DejaVu "
      "Sans,11'\nset output '@coupling.png@'\nset multiplot layout 2,1 title 'Coupling: {}'\n"
      "set grid\nset logscale y\nset format y '10^{{%L}}'\nset ylabel 'interface residual'\n"
      "plot 'coupling.csv' skip 1 using 1:3 with lines lc rgb '#c0c0c0' title 'predictor', "
      "'' skip 1 using 1:4 with lines lw 1.5 lc rgb '#1f4e9c' title 'accepted', {:g} with lines "
      "dt 2 lc rgb '#d62728' title 'tolerance'\n"
      "unset logscale y\nset format y '%g'\nset xlabel 't (s)'\nset ylabel 'per step'\n"
      "plot 'coupling.csv' skip 1 using 1:2 with steps lw 1.5 title 'sub-iterations', '' skip 1 "
      "using 1:($6/$2) with lines title 'inner iterations per sub-iteration'\n"
      "unset multiplot\n",
      l.flow, l.tolerance);
  RunGnuplot(out.path(), script, {"coupling.png"});
}

void ReportCoupled(std::ostream& os, const config::Case& c, const CoupledLabels& l,
                   const march::CoupledRunSummary& s, const std::string& out_name) {
  const march::LcoAnalysis& a = s.result.lco;
  os << fmt::format("lco couple: U = {:g} m/s, {}, {} structure, damping {}: {}\n",
                    c.flow.velocity, l.flow, structure::ToString(c.simulation.structure),
                    structure::ToString(c.simulation.damping),
                    march::ToString(a.verdict));
  os << "  " << a.message << "\n";
  if (a.verdict == march::Verdict::kLco)
    os << fmt::format("  pitch {:.4f} rad ({:.2f} deg), plunge {:.4f} m, frequency {:.3f} Hz\n",
                      a.pitch_amplitude, a.pitch_amplitude * 180.0 / M_PI, a.plunge_amplitude,
                      a.frequency_hz);
  const double nsteps = std::max<double>(1.0, s.log.size());
  const double wall = s.wall_seconds;
  os << fmt::format(
      "  {} steps of {:.4g} s, {:.2f} sub-iterations per step (max {}), {} not converged to {:g}; "
      "{:.1f} inner iterations per step; {:.1f} s ({:.0f} % flow, {:.0f} % grid, {:.0f} % "
      "structure)\n  results in {}/\n",
      s.log.size(), l.dt, s.subiterations_total / nsteps, s.subiterations_max, s.steps_not_converged,
      l.tolerance, s.inner_total / nsteps, wall, 100.0 * s.flow_seconds / std::max(wall, 1e-9),
      100.0 * s.grid_seconds / std::max(wall, 1e-9), 100.0 * s.structure_seconds / std::max(wall, 1e-9),
      out_name);
}

}  // namespace lcokit::io
