// lco simulate: one time-marched release and its LCO measurement.
#include <fmt/format.h>

#include <iostream>

#include "cli_internal.h"
#include "lcokit/io/output_folder.h"
#include "lcokit/io/progress.h"
#include "lcokit/io/rom_envelope.h"
#include "lcokit/io/simulation_output.h"
#include "lcokit/march/simulate.h"

namespace lcokit::cli {
namespace {

struct SimulateFlags {
  std::string case_path, out;
  MarchFlags march;
};

int CommandSimulate(const SimulateFlags& f) {
  const config::Case c = config::LoadCase(f.case_path, f.march.Overrides());
  const coupling::AeroelasticSystem system = config::MakeSystem(c);
  march::IntegratorOptions options = config::IntegratorOptionsOf(c);
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  PrintWarnings(c);

  io::Progress progress(fmt::format("simulate U = {:g} m/s", c.flow.velocity));
  options.progress = [&progress](double t, double fraction) {
    progress.Update(fraction, fmt::format("t = {:.2f} s", t));
  };
  const march::SimulationResult r =
      march::Simulate(system, config::ReleaseStateOf(c, system), c.simulation.t_end, options);
  progress.Done(r.integration.message);

  io::WriteSimulation(out.path(), c, r);
  if (!f.march.no_plots) io::PlotSimulation(out.path(), c, r);
  io::ReportSimulation(std::cout, c, r);
  std::cout << "  results in " << f.out << "/\n";
  PrintRomEnvelopeNote(io::RomEnvelopeNote(c, r));
  if (r.failed()) std::cerr << "lco: failed: the integrator: " << r.integration.message << "\n";
  return r.failed() ? 1 : 0;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<SimulateFlags>();
  CLI::App* cmd = app.add_subcommand("simulate", "Time-march the case from a release and measure the LCO");
  cmd->add_option("case", f->case_path, "Case file (TOML)")->required();
  f->march.Add(cmd, true);
  cmd->add_option("--out", f->out, "Output folder")->required();
  cmd->callback([f, exit_code]() { *exit_code = CommandSimulate(*f); });
}

}  // namespace lcokit::cli
