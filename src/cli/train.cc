// lco train: training data for aerodynamic ROMs (the subcommands live in train_*.cc).
#include "cli_internal.h"

namespace lcokit::cli {

void AddTrainCommands(CLI::App& app, int* exit_code) {
  CLI::App* train = app.add_subcommand(
      "train",
      "Training data for aerodynamic ROMs: excitation design, forced-motion campaigns, import");
  train->require_subcommand(1);
  AddTrainDesignCommand(train, exit_code);
  AddTrainRunCommand(train, exit_code);
  AddTrainImportCommand(train, exit_code);
  AddTrainFromRunCommand(train, exit_code);
}

}  // namespace lcokit::cli
