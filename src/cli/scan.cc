// lco scan: time-marched responses over a range of velocities (the brute-force bifurcation
// diagram that continuation replaces), in parallel threads.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <thread>

#include "cli_internal.h"
#include "lcokit/io/output_folder.h"
#include "lcokit/io/progress.h"
#include "lcokit/io/rom_envelope.h"
#include "lcokit/io/scan_output.h"
#include "lcokit/march/simulate.h"

namespace lcokit::cli {
namespace {

struct ScanFlags {
  std::string case_path, out;
  double from = NAN, to = NAN, step = 1.0;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  MarchFlags march;
};

int CommandScan(const ScanFlags& f) {
  const std::vector<double> velocities = VelocityList(f.from, f.to, f.step);
  const std::vector<config::Override> overrides = f.march.Overrides();
  const config::Case base = config::LoadCase(f.case_path, overrides);
  // Every point is validated before anything runs or is written.
  std::vector<config::Case> cases;
  std::vector<march::SimulationJob> jobs;
  for (double u : velocities) {
    std::vector<config::Override> o = overrides;
    o.push_back(config::Override::Number("flow.velocity", u, "--from/--to"));
    const config::Case& c = cases.emplace_back(config::LoadCase(f.case_path, o));
    coupling::AeroelasticSystem system = config::MakeSystem(c);
    const Eigen::VectorXd y0 = config::ReleaseStateOf(c, system);
    jobs.push_back({std::move(system), y0, c.simulation.t_end, config::IntegratorOptionsOf(c)});
  }
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  PrintWarnings(base);
  io::Progress progress(fmt::format("scan {} velocities", cases.size()));
  std::vector<march::SimulationResult> results;
  results = march::SimulateMany(jobs, f.jobs, /*keep_history=*/false, [&](double fraction, int i, const march::SimulationResult& r) {
    progress.Update(fraction, fmt::format("U = {:g} m/s: {}", cases[i].flow.velocity,
                                          march::ToString(r.lco.verdict)));
  });
  progress.Done();
  io::WriteScan(out, cases, results);
  io::ReportScan(std::cout, cases, results);
  std::cout << "  results in " << f.out << "/\n";
  PrintRomEnvelopeNote(io::RomEnvelopeNote(cases, results));
  if (!f.march.no_plots) io::PlotScan(out, base, velocities, results);
  const long failed = std::count_if(results.begin(), results.end(), [](const auto& r) { return r.failed(); });
  if (failed > 0) std::cerr << fmt::format("lco: failed: the integrator failed at {} of {} velocities\n", failed, results.size());
  return failed > 0 ? 1 : 0;
}

}  // namespace

void AddScanCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<ScanFlags>();
  CLI::App* cmd = app.add_subcommand(
      "scan", "Time-march the case at each velocity of a range (brute-force bifurcation diagram)");
  cmd->add_option("case", f->case_path, "Case file (TOML)")->required();
  cmd->add_option("--from", f->from, "First velocity, m/s")->required();
  cmd->add_option("--to", f->to, "Last velocity, m/s")->required();
  cmd->add_option("--step", f->step, "Velocity step, m/s (default 1)");
  cmd->add_option("--jobs", f->jobs, "Parallel threads (default: all cores)");
  f->march.Add(cmd, false);
  cmd->add_option("--out", f->out, "Output folder")->required();
  cmd->callback([f, exit_code]() { *exit_code = CommandScan(*f); });
}

}  // namespace lcokit::cli
