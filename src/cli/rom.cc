// lco rom fit | validate | info: the identified aerodynamic ROM (rom/rom_fit.h,
// aero/rom_model.h) from training datasets.
#include <fmt/format.h>

#include <iostream>

#include "cli_internal.h"
#include "lcokit/io/output_folder.h"
#include "lcokit/io/progress.h"
#include "lcokit/io/rom_output.h"
#include "lcokit/rom/rom_fit.h"

namespace lcokit::cli {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Paths(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

struct FitFlags {
  std::vector<std::string> datasets, holdout;
  std::string structure = "linear", order = "auto", out;
  int max_order = 4;
  bool allow_mixed_models = false, no_plots = false;
  io::RomPassMarks marks;
};

int CommandRomFit(const FitFlags& f) {
  rom::RomFitOptions o;
  o.structure = aero::ParseRomStructure(f.structure, "--structure");
  if (f.order != "auto") {
    try {
      std::size_t used = 0;
      o.order = std::stoi(f.order, &used);
      if (used != f.order.size()) throw std::invalid_argument(f.order);
    } catch (const std::exception&) {
      throw InputError("--order", fmt::format("\"{}\" is not a whole number or auto", f.order));
    }
    if (o.order < 1) throw InputError("--order", fmt::format("{} is not in 1..8 (or auto)", o.order));
  }
  o.max_order = f.max_order;
  o.allow_mixed_models = f.allow_mixed_models;
  o.pass_nrmse_cl = f.marks.max_nrmse_cl;
  o.pass_nrmse_cm = f.marks.max_nrmse_cm;
  o.Validate();
  // A campaign folder gives its training records; its validation records are held out.
  std::vector<rom::Dataset> training = rom::ReadDatasets(Paths(f.datasets), "training");
  std::vector<rom::Dataset> holdout = f.holdout.empty() ? std::vector<rom::Dataset>{} : rom::ReadDatasets(Paths(f.holdout));
  for (const std::string& d : f.datasets)
    if (!rom::IsDataset(d))
      for (rom::Dataset& v : rom::ReadDatasets({fs::path(d)}))
        if (rom::RoleOf(v) == "validation") holdout.push_back(std::move(v));
  rom::CheckFitInput(training, holdout, o);
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  io::Progress progress(fmt::format("ROM fit, {} records", training.size()));
  o.progress = progress.Callback();
  const rom::RomFitSummary s = rom::FitRom(training, holdout, o);
  progress.Done(s.converged ? "converged" : "not converged");
  bool passed = true;
  io::WriteRomFit(out, s, training, holdout, f.marks, !f.no_plots, &passed);
  io::ReportRomFit(std::cout, s, f.out, passed, f.marks);
  if (!s.converged) std::cerr << "lco: the fit did not converge (" << s.message << "): the model is not to be used\n";
  if (!passed) std::cerr << "lco: the model fails validation on the held-out records (fit.json)\n";
  return s.converged && passed ? 0 : 1;
}

struct ValidateFlags {
  std::string model, out;
  std::vector<std::string> datasets;
  bool no_plots = false;
  io::RomPassMarks marks;
};

int CommandRomValidate(const ValidateFlags& f) {
  const aero::RomFile rom = aero::ReadRom(f.model);
  const std::vector<rom::Dataset> records = rom::ReadDatasets(Paths(f.datasets));
  std::vector<rom::RomPrediction> ps;
  for (const rom::Dataset& d : records) ps.push_back(rom::PredictRecord(rom, d));
  const io::OutputFolder out = io::OutputFolder::Prepare(f.out, io::CommandLine());
  const bool passed = io::WriteRomValidation(out, f.model, ps, f.marks, !f.no_plots);
  io::ReportRomValidation(std::cout, ps, f.marks, f.out);
  return passed ? 0 : 1;
}

struct InfoFlags {
  std::string model, ks = "0.02,0.05,0.1,0.2,0.3,0.45";
  bool json = false;
};

int CommandRomInfo(const InfoFlags& f) {
  const aero::RomFile rom = aero::ReadRom(f.model);
  const std::vector<double> ks = ParseNumberList(f.ks, "--k", "a reduced frequency", 1e3);
  for (double k : ks)
    if (!(k > 0.0)) throw InputError("--k", fmt::format("{} is not a positive reduced frequency", k));
  if (f.json)
    std::cout << io::RomInfoJson(rom, ks).dump(1) << "\n";
  else
    io::ReportRomInfo(std::cout, f.model, rom, ks);
  return 0;
}

void AddMarks(CLI::App* cmd, io::RomPassMarks* m) {
  cmd->add_option("--max-nrmse-cl", m->max_nrmse_cl, "Pass mark of a record: NRMSE of CL (0.02)");
  cmd->add_option("--max-nrmse-cm", m->max_nrmse_cm, "Pass mark of a record: NRMSE of CM (0.05)");
}

}  // namespace

void AddRomCommands(CLI::App& app, int* exit_code) {
  CLI::App* rom = app.add_subcommand("rom", "Identified aerodynamic ROMs: fit, validate, info");
  rom->require_subcommand(1);
  auto ff = std::make_shared<FitFlags>();
  CLI::App* fit = rom->add_subcommand(
      "fit", "Fit a ROM to training datasets (a campaign folder: its training records, its validation records held out)");
  fit->add_option("datasets", ff->datasets, "Dataset or campaign folders")->required();
  fit->add_option("--structure", ff->structure, "linear | nonlinear (default linear)");
  fit->add_option("--order", ff->order, "Lag poles: N or auto (default auto: 1..--max-order)");
  fit->add_option("--max-order", ff->max_order, "Largest order tried by --order auto (4)");
  fit->add_option("--holdout", ff->holdout, "Held-out dataset or campaign folders (order and term selection, validation)");
  fit->add_flag("--allow-mixed-models", ff->allow_mixed_models, "Fit records of different flow models together");
  AddMarks(fit, &ff->marks);
  fit->add_flag("--no-plots", ff->no_plots, "Skip the PNG plots");
  fit->add_option("--out", ff->out, "Output folder")->required();
  fit->callback([ff, exit_code]() { *exit_code = CommandRomFit(*ff); });

  auto vf = std::make_shared<ValidateFlags>();
  CLI::App* val = rom->add_subcommand("validate", "A ROM's prediction of datasets: NRMSE, worst segments, overlays");
  val->add_option("model", vf->model, "The ROM file (*.rom.json)")->required();
  val->add_option("datasets", vf->datasets, "Dataset or campaign folders")->required();
  AddMarks(val, &vf->marks);
  val->add_flag("--no-plots", vf->no_plots, "Skip the PNG plots");
  val->add_option("--out", vf->out, "Output folder")->required();
  val->callback([vf, exit_code]() { *exit_code = CommandRomValidate(*vf); });

  auto inf = std::make_shared<InfoFlags>();
  CLI::App* info = rom->add_subcommand("info", "A ROM's poles, static lift slope, envelope and frequency response");
  info->add_option("model", inf->model, "The ROM file (*.rom.json)")->required();
  info->add_option("--k", inf->ks, "Reduced frequencies k = omega b / U: \"0.05,0.1\" or from:to:step");
  info->add_flag("--json", inf->json, "One JSON object on stdout");
  info->callback([inf, exit_code]() { *exit_code = CommandRomInfo(*inf); });
}

}  // namespace lcokit::cli
