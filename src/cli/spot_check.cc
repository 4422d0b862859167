// lco spot-check: coupled runs (RANS or analytic flow) started on the predicted cycles of a
// bifurcation diagram, at the points that matter (spot/spot_check.h).
#include <fmt/format.h>

#include <iostream>
#include <optional>
#include <sstream>

#include "cli_internal.h"
#include "lcokit/config/setup.h"
#include "lcokit/io/coupled_output.h"
#include "lcokit/io/progress.h"
#include "lcokit/io/spot_output.h"
#include "lcokit/rom/training_run.h"
#include "lcokit/spot/spot_check.h"

namespace lcokit::cli {
namespace {

std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string w; std::getline(ss, w, ',');)
    if (!w.empty()) out.push_back(w);
  return out;
}

int CommandSpotCheck(const SpotFlags& f) {
  spot::SpotCheckOptions o = f.options;
  o.points = Words(f.points);
  if (!f.at.empty()) o.at = ParseNumberList(f.at, "--at", "a velocity in m/s", 1e4);
  o.out = f.out;
  o.Validate();
  const spot::BranchRun branch = spot::LoadBranch(f.branch);
  const std::vector<spot::CheckPoint> points = spot::PickPoints(branch, o);
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  std::optional<io::OutputFolder> training;
  if (!f.add_to_training.empty()) training.emplace(io::OutputFolder::Prepare(f.add_to_training, io::CommandLine(), "--add-to-training"));
  std::cerr << fmt::format("lco spot-check: {} checks of {} with the {} flow\n", points.size(), f.branch, o.model);
  io::Progress progress(fmt::format("spot-check {} points", points.size()));
  o.progress = progress.Callback();
  const bool plots = !f.no_plots;
  o.on_run = [&](const spot::CheckPoint& p, const config::Case& c, const march::CoupledRunSummary& s) {
    const io::OutputFolder dir = io::OutputFolder::Prepare(out / p.name, io::CommandLine(), "--out");
    const std::string flow = config::IsAnalyticFlowModel(o.model) ? config::AeroModelLabel(c) : config::CfdFlowLabel(o.model);
    const double dt = config::CoupledTimeStepOf(c);
    const io::CoupledLabels labels{o.model, flow, config::CouplingOptionsOf(c, dt).tolerance, dt};
    io::WriteCoupled(dir, c, labels, s);
    if (plots) io::PlotCoupled(dir, c, labels, s);
    if (!f.add_to_training.empty() && !s.initial_diverged && s.result.history.size() > 1) {
      const nlohmann::json signal = {{"type", "spot check"}, {"branch", f.branch}, {"check", p.name},
                                     {"lead_in_cycles", o.lead_in_cycles}, {"velocity_m_s", p.velocity}};
      const rom::Dataset d = rom::CoupledRunDataset(c, o.model, s, signal);
      const std::string name = fmt::format("spot-{}_U{:g}_{}", p.name, p.velocity, d.manifest.flow_model);
      rom::WriteDataset(std::filesystem::path(f.add_to_training) / name, d.manifest, d.record);
    }
  };
  const std::vector<spot::CheckResult> results = spot::RunSpotChecks(branch, points, o);
  progress.Done();
  io::WriteSpotChecks(out, branch, o, results);
  if (plots) io::PlotSpotChecks(out, branch, results);
  io::ReportSpotChecks(std::cout, results);
  std::cout << "  results in " << f.out << "/ (spot_checks.json, spot_checks.csv" << (plots ? ", spot_checks.png" : "")
            << ")\n";
  for (const auto& r : results)
    if (r.status != "pass") return 1;
  return 0;
}

}  // namespace

int SpotCheck(const SpotFlags& f) { return CommandSpotCheck(f); }

void AddSpotCheckCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<SpotFlags>();
  spot::SpotCheckOptions& o = f->options;
  CLI::App* cmd = app.add_subcommand(
      "spot-check", "Coupled runs (RANS or analytic flow) started on the predicted cycles of a bifurcation diagram "
                    "(an lco branch folder): folds with their hysteresis, the largest amplitude, the ends, velocities");
  cmd->add_option("branch", f->branch, "The --out folder of lco branch (branch.json)")->required();
  cmd->add_option("--points", f->points, "fold, max-amplitude, ends (comma-separated)");
  cmd->add_option("--at", f->at, "Velocities on the stable branch, m/s: 17,18 or 16:20:1");
  cmd->add_option("--at-amplitude", o.at_amplitude, "With --at: the cycle there of about this pitch amplitude (rad), not the largest stable one");
  cmd->add_option("--model", o.model, "Flow: sa | sst | ke | laminar | euler | quasi-steady | theodorsen | rom:FILE (default sa)");
  cmd->add_option("--cycles", o.max_cycles, "At most this many cycles after the release (default 16)");
  cmd->add_option("--min-cycles", o.min_cycles, "At least this many cycles after the release (default 5)");
  cmd->add_option("--lead-in-cycles", o.lead_in_cycles, "Periods of prescribed motion before the release (default 2)");
  cmd->add_option("--fold-offset", o.fold_offset, "Hysteresis checks this far below and above a fold, m/s (default 0.5)");
  cmd->add_option("--settle-tolerance", o.settle_tolerance, "Settled: pitch peaks change less than this per cycle (default 2e-3)");
  cmd->add_option("--tolerance-amplitude", o.tolerance_amplitude, "Pass: amplitudes within this (relative, default 0.02)");
  cmd->add_option("--tolerance-frequency", o.tolerance_frequency, "Pass: frequency within this (relative, default 0.01)");
  cmd->add_option("--jobs", o.jobs, "Checks run at the same time (default 1)");
  cmd->add_flag("--resume", o.resume, "Keep the checks with a result in --out, continue those with a checkpoint");
  cmd->add_option("--add-to-training", f->add_to_training,
                  "Write each check's record (motion and loads) as a training dataset in this folder");
  cmd->add_flag("--no-plots", f->no_plots, "Skip the PNG plots");
  cmd->add_option("--stop-after-step", o.stop_after, "Testing: stop abruptly after step N of a check, as if killed")
      ->group("");  // Hidden.
  cmd->add_option("--out", f->out, "Output folder")->required();
  cmd->callback([f, exit_code]() { *exit_code = CommandSpotCheck(*f); });
}

}  // namespace lcokit::cli
