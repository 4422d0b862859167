// lco train from-run: a coupled run's folder (lco couple --out, a spot check's point) as a
// training dataset (rom::ReadCoupledRunDataset): the free LCO a ROM is for, in the fit beside
// the forced motions.
#include <fmt/format.h>

#include <iostream>

#include "cli_internal.h"
#include "lcokit/io/import_output.h"
#include "lcokit/io/output_folder.h"
#include "lcokit/rom/training_run.h"

namespace lcokit::cli {
namespace {

struct FromRunFlags {
  std::string run, case_path, out;
  std::vector<std::string> set;
  bool no_plots = false;
};

int CommandTrainFromRun(const FromRunFlags& f) {
  // Everything is read and checked before the output folder is touched.
  const std::filesystem::path case_file = f.case_path.empty() ? rom::CoupledRunCaseFile(f.run) : std::filesystem::path(f.case_path);
  if (!std::filesystem::exists(case_file))
    throw InputError(f.case_path.empty() ? f.run + "/summary.json: case.file" : "--case",
                     fmt::format("no case file {} (give the run's case with --case)", case_file.string()));
  const config::Case c = config::LoadCase(case_file, SetOverrides(f.set));
  rom::Dataset d = rom::ReadCoupledRunDataset(f.run, c);
  d.manifest.notes.insert(d.manifest.notes.begin(), fmt::format("section, flow and grid from {}", case_file.string()));
  for (const auto& w : c.warnings) std::cerr << "lco: warning: " << w << "\n";
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  rom::WriteDataset(out.path(), d.manifest, d.record);
  const rom::ImportedDataset shown{d.manifest, d.record};
  const bool plotted = !f.no_plots && io::PlotImport(out, shown);
  io::ReportImport(std::cout, shown, f.out, plotted);
  return 0;
}

}  // namespace

void AddTrainFromRunCommand(CLI::App* train, int* exit_code) {
  auto f = std::make_shared<FromRunFlags>();
  CLI::App* cmd = train->add_subcommand(
      "from-run",
      "A coupled run's folder (lco couple --out, or a point of lco spot-check) as a training dataset: "
      "loads.csv, dataset.json, import.png");
  cmd->add_option("run", f->run, "The run's folder (history.csv, coupling.csv, summary.json)")->required();
  cmd->add_option("--case", f->case_path, "The run's case file (default: the one its summary.json names)");
  cmd->add_option("--set", f->set, "Override a case key: KEY=VALUE (repeatable), as the run had them");
  cmd->add_flag("--no-plots", f->no_plots, "Skip import.png");
  cmd->add_option("--out", f->out, "Output folder (the dataset)")->required();
  cmd->callback([f, exit_code]() { *exit_code = CommandTrainFromRun(*f); });
}

}  // namespace lcokit::cli
