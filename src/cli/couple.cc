// lco couple: the structure and a flow module (the embedded RANS solver or an analytic model)
// advanced together, strongly coupled, from the wind-tunnel release until the motion settles
// (issue "RANS-coupled aeroelastic runs"). Writes what lco simulate writes, plus the loads and
// the coupling residuals; checkpoints, and resumes a killed run to the identical result.
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli_internal.h"
#include "lcokit/cfd/flow_io.h"
#include "lcokit/coupling/cfd_flow_module.h"
#include "lcokit/coupling/partitioned.h"
#include "lcokit/core/atomic_file.h"
#include "lcokit/core/checkpoint_io.h"

namespace lcokit::cli {
namespace {

// What the embedded flow solver computes, as a summary names it.
std::string CfdFlowLabel(const std::string& model) {
  if (model == "euler") return "Euler";
  if (model == "laminar") return "laminar Navier-Stokes";
  return "RANS " + model;
}


struct CoupleFlags {
  MarchFlags march;
  std::string case_path, out, model;
  bool resume = false;
  int stop_after = 0;  // Testing: die abruptly (as if killed) after this step.
};

bool IsAnalytic(const std::string& model) {
  return model == "quasi-steady" || model == "theodorsen";
}

// The per-step log beside the history (coupling.csv), kept in memory and checkpointed.
struct CouplingLog {
  std::vector<std::int32_t> subiterations, inner_iterations, converged, inner_converged;
  std::vector<double> first_residual, residual, cl, cd, cm;
  void Add(const coupling::CoupledStepRecord& r) {
    subiterations.push_back(r.subiterations);
    inner_iterations.push_back(r.inner_iterations);
    converged.push_back(r.converged ? 1 : 0);
    inner_converged.push_back(r.inner_converged ? 1 : 0);
    first_residual.push_back(r.first_residual);
    residual.push_back(r.residual);
    cl.push_back(r.flow.cl);
    cd.push_back(r.flow.cd);
    cm.push_back(r.flow.cm);
  }
  size_t size() const { return residual.size(); }
};

using checkpoint::GetVector;
using checkpoint::PutVector;

template <typename F>
void ForEachTable(march::History* h, CouplingLog* log, F&& f) {
  for (auto* v : {&h->t, &h->h, &h->alpha, &h->hdot, &h->alphadot, &h->hddot, &h->alphaddot,
                  &h->lift, &h->moment, &log->first_residual, &log->residual, &log->cl, &log->cd,
                  &log->cm})
    f(v);
  for (auto* v : {&log->subiterations, &log->inner_iterations, &log->converged,
                  &log->inner_converged})
    f(v);
}

void WriteCouplingCsv(const std::filesystem::path& path, const march::History& h,
                      const CouplingLog& log) {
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

void Record(march::History* h, double t, const coupling::InterfaceMotion& m,
            const coupling::InterfaceLoads& f) {
  h->t.push_back(t);
  h->h.push_back(m.h);
  h->alpha.push_back(m.alpha);
  h->hdot.push_back(m.hdot);
  h->alphadot.push_back(m.alphadot);
  h->hddot.push_back(m.hddot);
  h->alphaddot.push_back(m.alphaddot);
  h->lift.push_back(f.lift);
  h->moment.push_back(f.moment);
}

constexpr char kMagic[9] = "LCOCOU01";

int CommandCouple(const CoupleFlags& f) {
  // The case with the flags applied; the model decides which module takes the flow.
  std::vector<config::Override> overrides = f.march.Overrides();
  const std::string model = f.model.empty() ? "sa" : f.model;
  const bool analytic = IsAnalytic(model);
  if (analytic) {
    overrides.push_back({"aero.model=\"" + model + "\"", "--model"});
  } else {
    if (model != "euler" && model != "laminar" && model != "sa" && model != "sst" && model != "ke")
      throw InputError("--model", fmt::format("\"{}\" is not one of sa, sst, ke, laminar, euler, "
                                              "quasi-steady, theodorsen",
                                              model));
    overrides.push_back({"cfd.model=\"" + model + "\"", "--model"});
  }
  const config::Case c = config::LoadCase(f.case_path, overrides);
  const double u = c.flow.velocity;
  if (!(u > 0.0))
    throw InputError(f.march.velocity ? "--velocity" : c.source + ":flow.velocity",
                     fmt::format("{} m/s: a coupled run needs a positive velocity", u));
  const structure::NataStructure structure = config::MakeStructure(c);
  const double chord = 2.0 * c.structure.semichord;

  // Time step: the case's, or steps_per_cycle per period of the highest in-vacuo mode.
  const double f_max = structure.InVacuoModes().frequency_hz.maxCoeff();
  const double dt = c.coupling.time_step > 0.0 ? c.coupling.time_step
                                               : 1.0 / (c.coupling.steps_per_cycle * f_max);
  const int steps = static_cast<int>(std::llround(c.simulation.t_end / dt));
  if (steps < 1 || steps > 10000000)
    throw InputError(c.source + ":coupling.time_step",
                     fmt::format("{} steps of {:g} s over {:g} s", steps, dt, c.simulation.t_end));
  coupling::CouplingOptions co;
  co.dt = dt;
  co.tolerance = c.coupling.tolerance;
  co.max_subiterations = c.coupling.max_subiterations;
  co.initial_relaxation = c.coupling.relaxation;
  co.chord = chord;
  co.velocity = u;
  try {
    co.Validate();
  } catch (const InputError& e) {
    throw InputError(c.source + ":" + e.where(), e.complaint());
  }

  std::unique_ptr<coupling::FlowModule> flow_module;
  std::string flow_description;
  if (analytic) {
    flow_module = coupling::MakeAnalyticFlowModule(config::MakeAeroModel(c), u);
    flow_description = model + " (analytic)";
  } else {
    const CfdSetup setup = MakeCfdSetup(c);
    coupling::CfdFlowSetup cs{.grid = GenerateChordGrid(c, setup),
                              .pivot = Eigen::Vector2d(c.cfd.moment_reference, 0.0),
                              .conditions = {},
                              .solver = setup.solver,
                              .dual = {},
                              .chord = chord,
                              .velocity = u,
                              .density = c.flow.density,
                              .span = c.structure.span,
                              .steady_progress = nullptr};
    cs.conditions.reynolds = setup.reynolds;
    cs.conditions.moment_reference = cs.pivot;
    cs.solver.point_vortex = false;  // In unsteady flow the far field sees the shed wake too.
    cs.dual.dt = dt * u / chord;
    cs.dual.max_inner = c.cfd.max_inner;
    cs.dual.inner_drop = c.cfd.inner_drop;
    try {
      cs.dual.Validate();
    } catch (const InputError& e) {
      throw InputError(c.source + ":" + e.where(), e.complaint());
    }
    flow_description = fmt::format("{} on NACA {} {}x{}, Re {:.4g}", CfdFlowLabel(model),
                                   setup.section.code,
                                   setup.grid.ni, setup.grid.nj, setup.reynolds);
    flow_module = coupling::MakeCfdFlowModule(std::move(cs));
  }

  const std::filesystem::path dir(f.out);
  const std::filesystem::path checkpoint = dir / "checkpoint.bin";
  if (f.resume && !std::filesystem::exists(checkpoint))
    throw InputError("--resume", fmt::format("no checkpoint in {} to resume from", f.out));
  if (!f.resume) PrepareOutputDirectory(dir);  // All input is valid from here on.

  coupling::PartitionedCoupling run(coupling::StructureStepper(structure), std::move(flow_module),
                                    co);
  const Eigen::Vector4d y0(c.simulation.h0, c.simulation.alpha0, 0.0, 0.0);
  march::History history;
  CouplingLog log;
  std::cerr << fmt::format(
      "lco couple: U {:g} m/s, {} structure, damping {}; flow {}; {} steps of {:.5g} s "
      "(tolerance {:g}, up to {} sub-iterations)\n",
      u, c.simulation.structure, c.simulation.damping, flow_description, steps, dt, co.tolerance,
      co.max_subiterations);
  if (f.resume) {
    std::ifstream in(checkpoint, std::ios::binary);
    const std::string where = checkpoint.string();
    char magic[8];
    in.read(magic, 8);
    if (!in || std::string(magic, 8) != std::string(kMagic, 8))
      throw InputError(where, "is not a checkpoint of lco couple (or of another version)");
    run.Resume(y0, in, where);
    ForEachTable(&history, &log, [&](auto* v) { GetVector(in, v, where); });
    if (history.size() != static_cast<size_t>(run.step()) + 1 || log.size() + 1 != history.size())
      throw InputError(where, "checkpoint tables do not match its step");
    std::cerr << fmt::format("lco couple: resuming at step {} of {} (t = {:.4g} s)\n",
                             run.step() + 1, steps, run.time());
  } else {
    const coupling::FlowSolveRecord r0 = run.Initialise(y0);
    if (!analytic)
      std::cerr << fmt::format("lco couple: settled flow at the release: {}\n", r0.message);
    if (r0.diverged) {
      std::cerr << "lco couple: the initial flow diverged: " << r0.message << "\n";
      return 1;
    }
    Record(&history, 0.0, run.structure().motion(), run.structure().loads());
  }

  auto save = [&]() {
    WriteHistoryCsv(dir / "history.csv", history);
    WriteCouplingCsv(dir / "coupling.csv", history, log);
    AtomicOutputFile cp(checkpoint);
    cp.stream().write(kMagic, 8);
    run.Save(cp.stream());
    ForEachTable(&history, &log, [&](auto* v) { PutVector(cp.stream(), *v); });
    cp.Commit();
  };
  Progress progress(fmt::format("couple U = {:g} m/s", u));
  bool diverged = false;
  std::string divergence;
  double flow_s = 0.0, grid_s = 0.0, structure_s = 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  auto last_save = wall_start;
  bool saved = false;
  for (int n = run.step() + 1; n <= steps; ++n) {
    const coupling::CoupledStepRecord r = run.Advance();
    flow_s += r.flow_seconds;
    grid_s += r.grid_seconds;
    structure_s += r.structure_seconds;
    if (r.diverged) {
      diverged = true;
      divergence = r.message;
      break;
    }
    Record(&history, n * dt, run.structure().motion(), run.structure().loads());
    log.Add(r);
    progress.Update(static_cast<double>(n) / steps,
                    fmt::format("t {:.3f} s, alpha {:+.4f} rad, {} sub-it., residual {:.1e}",
                                n * dt, history.alpha.back(), r.subiterations, r.residual));
    // Every checkpoint_every steps, but at most once per 5 s of wall time after the first: the
    // files hold the whole record, and rewriting it every few milliseconds (an analytic flow)
    // would cost more than the run.
    if (n % c.coupling.checkpoint_every == 0 &&
        (!saved || std::chrono::steady_clock::now() - last_save > std::chrono::seconds(5))) {
      save();
      saved = true;
      last_save = std::chrono::steady_clock::now();
    }
    if (n == f.stop_after) std::_Exit(3);  // As a kill would: no flushing, no final files.
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start)
                          .count();
  progress.Done(diverged ? divergence : "");
  save();

  // The analysis and the files of lco simulate, from the history as recorded.
  march::SimulationResult result;
  result.history = history;
  result.lco = march::AnalyzeLco(history, diverged);
  if (diverged) result.lco.message = divergence;
  result.integration.termination =
      diverged ? march::Termination::kDiverged : march::Termination::kCompleted;
  result.integration.message = diverged ? divergence : "completed";
  result.integration.t_final = history.t.back();
  result.integration.steps = static_cast<long>(log.size());
  result.integration.wall_seconds = wall;
  config::Case shown = c;
  shown.aero.model = analytic ? model : CfdFlowLabel(model);
  nlohmann::json j = SummaryJson(shown, result);
  j["integrator"]["method"] = "partitioned BDF2 (strong coupling, Aitken relaxation)";
  j["integrator"]["time_step_s"] = dt;
  int sub_total = 0, sub_max = 0, unconverged = 0, inner_total = 0, inner_unconverged = 0;
  double residual_max = 0.0;
  for (size_t k = 0; k < log.size(); ++k) {
    sub_total += log.subiterations[k];
    sub_max = std::max(sub_max, log.subiterations[k]);
    unconverged += log.converged[k] ? 0 : 1;
    inner_total += log.inner_iterations[k];
    inner_unconverged += log.inner_converged[k] ? 0 : 1;
    residual_max = std::max(residual_max, log.residual[k]);
  }
  const double nsteps = std::max<double>(1.0, log.size());
  j["coupling"] = {{"flow", flow_description},
                   {"time_step_s", dt},
                   {"steps", log.size()},
                   {"tolerance", co.tolerance},
                   {"subiterations_mean", sub_total / nsteps},
                   {"subiterations_max", sub_max},
                   {"steps_not_converged", unconverged},
                   {"residual_max", residual_max},
                   {"inner_iterations_mean", inner_total / nsteps},
                   {"steps_inner_not_converged", inner_unconverged}};
  const double accounted = flow_s + grid_s + structure_s;
  j["timing"] = {{"wall_seconds_this_run", wall},
                 {"flow_seconds", flow_s},
                 {"grid_motion_seconds", grid_s},
                 {"structure_seconds", structure_s},
                 {"other_seconds", std::max(0.0, wall - accounted)},
                 {"note", "wall time of this process (a resumed run: since the resume)"}};
  if (!result.lco.pitch_psd.frequency_hz.empty()) WritePsdCsv(dir / "psd.csv", result.lco);
  WriteJson(dir / "summary.json", j);
  if (!f.march.no_plots) {
    PlotSimulation(dir, shown, result);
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
        flow_description, co.tolerance);
    RunGnuplot(dir, script, {"coupling.png"});
  }

  const march::LcoAnalysis& a = result.lco;
  std::cout << fmt::format("lco couple: U = {:g} m/s, {}, {} structure, damping {}: {}\n", u,
                           flow_description, c.simulation.structure, c.simulation.damping,
                           march::ToString(a.verdict));
  std::cout << "  " << a.message << "\n";
  if (a.verdict == march::Verdict::kLco)
    std::cout << fmt::format(
        "  pitch {:.4f} rad ({:.2f} deg), plunge {:.4f} m, frequency {:.3f} Hz\n",
        a.pitch_amplitude, a.pitch_amplitude * 180.0 / M_PI, a.plunge_amplitude, a.frequency_hz);
  std::cout << fmt::format(
      "  {} steps of {:.4g} s, {:.2f} sub-iterations per step (max {}), {} not converged to {:g}; "
      "{:.1f} inner iterations per step; {:.1f} s ({:.0f} % flow, {:.0f} % grid, {:.0f} % "
      "structure)\n  results in {}/\n",
      log.size(), dt, sub_total / nsteps, sub_max, unconverged, co.tolerance,
      inner_total / nsteps, wall, 100.0 * flow_s / std::max(wall, 1e-9),
      100.0 * grid_s / std::max(wall, 1e-9), 100.0 * structure_s / std::max(wall, 1e-9),
      dir.string());
  return diverged ? 1 : 0;
}

}  // namespace

void AddCoupleCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<CoupleFlags>();
  CLI::App* cmd = app.add_subcommand(
      "couple",
      "Structure and flow advanced together, strongly coupled (RANS or analytic flow): "
      "history.csv, coupling.csv, summary.json and plots as lco simulate");
  cmd->add_option("case", f->case_path, "Case file (TOML)")->required();
  cmd->add_option("--model", f->model,
                  "Flow module: sa | sst | ke | laminar | euler (RANS solver, cfd.model) or "
                  "quasi-steady | theodorsen (analytic); default sa");
  f->march.Add(cmd, /*with_velocity=*/true, /*analytic_flags=*/false);
  cmd->add_flag("--resume", f->resume,
                "Continue a killed run from the checkpoint in --out (identical result)");
  cmd->add_option("--stop-after-step", f->stop_after,
                  "Testing: stop abruptly after step N, as if killed")
      ->group("");  // Hidden.
  cmd->add_option("--out", f->out, "Output folder")->required();
  cmd->callback([f, exit_code]() { *exit_code = CommandCouple(*f); });
}

}  // namespace lcokit::cli
