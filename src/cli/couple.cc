// lco couple: the structure and a flow module (the embedded RANS solver or an analytic model)
// advanced together, strongly coupled, from the wind-tunnel release until the motion settles.
// Writes what lco simulate writes, plus the loads and the coupling residuals; checkpoints, and
// resumes a killed run to the identical result.
#include <fmt/format.h>

#include <iostream>

#include "cli_internal.h"
#include "lcokit/config/setup.h"
#include "lcokit/io/coupled_output.h"
#include "lcokit/io/progress.h"
#include "lcokit/io/rom_envelope.h"
#include "lcokit/march/coupled_run.h"

namespace lcokit::cli {
namespace {

struct CoupleFlags {
  MarchFlags march;
  std::string case_path, out, model;
  bool resume = false;
  int stop_after = 0;  // Testing: die abruptly (as if killed) after this step.
};

// The case with the flags applied; the model decides which module takes the flow.
std::vector<config::Override> CoupleOverrides(const CoupleFlags& f, const std::string& model) {
  std::vector<config::Override> overrides = f.march.Overrides();
  overrides.push_back(config::CoupledModelOverride(model, "--model"));
  return overrides;
}

int CommandCouple(const CoupleFlags& f) {
  const std::string model = f.model.empty() ? "sa" : f.model;
  const std::vector<config::Override> overrides = CoupleOverrides(f, model);
  const config::Case c = config::LoadCase(f.case_path, overrides);
  config::RequirePositiveVelocity(c, "a coupled run");
  const structure::NataStructure structure = config::MakeStructure(c);
  march::CoupledRunOptions o = config::CoupledRunOptionsOf(c);
  const double dt = o.coupling.dt;
  o.checkpoint = std::filesystem::path(f.out) / "checkpoint.bin";
  o.fingerprint = CaseFingerprint(c).Add("--model", model);
  o.resume = f.resume;
  o.stop_after = f.stop_after;
  io::Progress settling("couple: settling the flow at the release", 2.0);
  config::CoupledFlow flow = config::MakeCoupledFlow(c, model, dt, [&](const cfd::IterationRecord& r) {
    settling.Update(std::min(0.99, r.iteration / 600.0),
                    fmt::format("steady iteration {}, CL {:.4f}", r.iteration, r.cl));
  });
  march::CheckResumable(o);
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  PrintWarnings(c);
  std::cerr << fmt::format(
      "lco couple: U {:g} m/s, {} structure, damping {}; flow {}; {} steps of {:.5g} s "
      "(tolerance {:g}, up to {} sub-iterations)\n",
      c.flow.velocity, structure::ToString(c.simulation.structure),
      structure::ToString(c.simulation.damping), flow.description, o.steps, dt,
      o.coupling.tolerance, o.coupling.max_subiterations);
  io::Progress progress(fmt::format("couple U = {:g} m/s", c.flow.velocity));
  o.progress = progress.Callback();
  o.log = io::Log;
  o.on_checkpoint = [&](const march::History& h, const march::CouplingLog& log) {
    io::WriteCoupledRecord(out, h, log);
  };
  const march::CoupledRunSummary s = march::RunCoupled(structure, std::move(flow.module), o);
  if (s.initial_diverged) return 1;
  const bool diverged = s.result.integration.termination == march::Termination::kDiverged;
  progress.Done(diverged ? s.result.integration.message : "");
  const io::CoupledLabels labels{model, flow.description, o.coupling.tolerance, dt};
  io::WriteCoupled(out, c, labels, s);
  if (!f.march.no_plots) io::PlotCoupled(out, c, labels, s);
  io::ReportCoupled(std::cout, c, labels, s, f.out);
  if (config::IsAnalyticFlowModel(model)) PrintRomEnvelopeNote(io::RomEnvelopeNote(c, s.result));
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
                  "quasi-steady | theodorsen | rom:FILE (analytic, an identified ROM); default sa");
  f->march.Add(cmd, /*with_velocity=*/true, /*analytic_flags=*/false);
  cmd->add_flag("--resume", f->resume, "Continue a killed run from the checkpoint in --out (identical result)");
  cmd->add_option("--stop-after-step", f->stop_after, "Testing: stop abruptly after step N, as if killed")
      ->group("");  // Hidden.
  cmd->add_option("--out", f->out, "Output folder")->required();
  cmd->callback([f, exit_code]() { *exit_code = CommandCouple(*f); });
}

}  // namespace lcokit::cli
