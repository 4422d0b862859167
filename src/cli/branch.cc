// lco branch: the bifurcation diagram by harmonic balance and continuation.
#include <fmt/format.h>

#include <iostream>
#include <sstream>

#include "cli_internal.h"
#include "lcokit/config/case_family.h"
#include "lcokit/hb/bifurcation_study.h"
#include "lcokit/io/bifurcation_output.h"
#include "lcokit/io/progress.h"
#include "lcokit/io/rom_envelope.h"

namespace lcokit::cli {
namespace {

struct BranchFlags {
  std::string case_path, out;
  std::string parameter = "flow.velocity";
  hb::BifurcationStudyOptions study;
  MarchFlags march;  // --aero, --structure, --damping, --set, --no-plots.
  // --spot-check POINTS [--spot-at U,...] [--spot-model M]: lco spot-check on this folder, into
  // OUT/spot-check.
  std::string spot_points, spot_at, spot_model = "sa";
};

int CommandBranch(const BranchFlags& f) {
  const std::vector<config::Override> overrides = f.march.Overrides();
  const config::Case c = config::LoadCase(f.case_path, overrides);  // Everything validated first.
  f.study.Validate();
  std::unique_ptr<coupling::AeroelasticFamily> family;
  if (f.parameter == "flow.velocity") {
    if (f.study.from < 0.0)
      throw InputError("--from", fmt::format("{}: a velocity must be >= 0", f.study.from));
    family = std::make_unique<coupling::VelocityFamily>(config::MakeSystem(c));
  } else {
    auto cases = std::make_unique<config::CaseFamily>(ReadTextFile(f.case_path), f.case_path,
                                                      overrides, f.parameter, f.study.from);
    cases->CaseAt(f.study.to);  // The case must be valid at both ends of the range.
    family = std::move(cases);
  }
  SpotFlags spot;  // The spot checks asked for, checked before the branch is computed.
  if (!f.spot_points.empty() || !f.spot_at.empty()) {
    spot.branch = f.out;
    spot.points = f.spot_points;
    spot.at = f.spot_at;
    spot.options.model = f.spot_model;
    spot.no_plots = f.march.no_plots;
    spot.out = (std::filesystem::path(f.out) / "spot-check").string();
    if (f.parameter != "flow.velocity") throw InputError("--spot-check", "spot checks need a branch in flow.velocity");
    // The flags checked now, before the branch is computed (the points' velocities are checked
    // against the branch afterwards): a misspelt point is not found after a minute of work.
    spot::SpotCheckOptions o = spot.options;
    o.points = {};
    std::stringstream words(f.spot_points);
    for (std::string w; std::getline(words, w, ',');)
      if (!w.empty()) o.points.push_back(w);
    try {
      o.at = f.spot_at.empty() ? std::vector<double>{} : ParseNumberList(f.spot_at, "--spot-at", "a velocity in m/s", 1e4);
      o.Validate();
    } catch (const InputError& e) {
      const std::string flag = e.where() == "--points" ? "--spot-check" : e.where() == "--at" ? "--spot-at" : e.where();
      throw InputError(flag, e.complaint());
    }
  }
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  PrintWarnings(c);
  io::Progress progress("branch");
  hb::BifurcationStudyOptions options = f.study;
  options.progress = progress.Callback();
  const hb::BifurcationSummary s = hb::RunBifurcationStudy(*family, options);
  progress.Done();
  if (!s.failure.empty()) {
    std::cerr << "lco: failed: " << s.failure << "\n";
    return 1;
  }

  const io::BifurcationLabels labels{f.parameter, f.study.from, f.study.to, f.study};
  io::WriteBifurcation(out, c, labels, s);
  io::ReportBifurcation(std::cout, c, labels, s);
  std::cout << "  results in " << f.out << "/\n";
  PrintRomEnvelopeNote(io::RomEnvelopeNote(c, f.parameter, s));
  if (!f.march.no_plots) io::PlotBifurcation(out, c, labels, s);
  if (spot.branch.empty()) return 0;
  return SpotCheck(spot);
}

}  // namespace

void AddBranchCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<BranchFlags>();
  hb::BifurcationStudyOptions& s = f->study;
  CLI::App* cmd = app.add_subcommand(
      "branch", "Bifurcation diagram by harmonic balance and continuation: equilibria, Hopf "
                "points, LCO branches, folds, Floquet stability");
  cmd->add_option("case", f->case_path, "Case file (TOML)")->required();
  cmd->add_option("--parameter", f->parameter, "Continuation parameter: any numeric case key (default flow.velocity)");
  cmd->add_option("--from", s.from, "Start of the range")->required();
  cmd->add_option("--to", s.to, "End of the range")->required();
  cmd->add_option("--harmonics", s.harmonics, "Harmonics kept (default 0: adaptive)");
  cmd->add_option("--samples", s.time_samples, "AFT time samples per period (default 0: adaptive)");
  cmd->add_option("--check-marching", s.check_marching, "Time-march K stable branch points and compare");
  cmd->add_option("--seeds", s.seeds, "Time-marched seeds tried for branches without a Hopf point (default 3)");
  cmd->add_option("--seed-alpha0", s.seed_alpha0, "Release pitch of the seed runs, rad (default 0.2)");
  cmd->add_option("--seed-h0", s.seed_h0, "Release plunge of the seed runs, m (default 0)");
  cmd->add_option("--seed-t-end", s.seed_t_end, "Length of the seed runs, s (default 30)");
  MarchFlags& m = f->march;
  cmd->add_option("--aero", m.aero,
                  "Aerodynamic model: quasi-steady | theodorsen | none | rom:FILE (aero.model)");
  cmd->add_option("--structure", m.structure, "Structure variant (simulation.structure)");
  cmd->add_option("--damping", m.damping, "Damping variant (simulation.damping)");
  cmd->add_option("--set", m.set, "Override any case key: KEY=VALUE (repeatable)");
  cmd->add_flag("--no-plots", m.no_plots, "Skip the PNG plots");
  cmd->add_option("--spot-check", f->spot_points, "Then lco spot-check these points (fold, max-amplitude, ends) into OUT/spot-check");
  cmd->add_option("--spot-at", f->spot_at, "Then lco spot-check at these velocities (m/s)");
  cmd->add_option("--spot-model", f->spot_model, "The spot checks' flow (lco couple's --model; default sa)");
  cmd->add_option("--out", f->out, "Output folder")->required();
  cmd->callback([f, exit_code]() { *exit_code = CommandBranch(*f); });
}

}  // namespace lcokit::cli
