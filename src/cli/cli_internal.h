// Pieces shared by the lco commands (not a public header). A command is: flags -> the library's
// Options -> one library call -> result files, plots and a report (include/lcokit/io/).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lcokit/config/case.h"
#include "lcokit/core/checkpoint_file.h"
#include "lcokit/core/error.h"
#include "lcokit/spot/spot_check.h"

namespace lcokit::cli {

// Flags shared by the commands that march the system, applied as overrides of the case.
struct MarchFlags {
  std::vector<std::string> set;  // --set KEY=VALUE
  std::string aero, structure, damping, integrator;
  // Unset unless given (a given nan reaches the case validation and is rejected there).
  std::optional<double> velocity, h0, alpha0, t_end;
  bool no_plots = false;
  // analytic_flags: --aero and --integrator (the commands of the analytic ODE).
  void Add(CLI::App* app, bool with_velocity, bool analytic_flags = true);
  std::vector<config::Override> Overrides() const;
};

// The case's warnings on stderr ("lco: warning: ..."), once its input is known to be good (bad
// input is one line: the error).
void PrintWarnings(const config::Case& c);
// A note of io::RomEnvelopeNote on stderr ("lco: warning: ..."), if not empty.
void PrintRomEnvelopeNote(const std::string& note);

// The --set overrides of a command, in order.
std::vector<config::Override> SetOverrides(const std::vector<std::string>& set);

// The case of a flow-solver command with its --set, --velocity and --model applied; a velocity
// that is not positive is an InputError naming its origin (`what`: "a polar", ...).
config::Case LoadCfdCase(const std::string& path, const std::vector<std::string>& set,
                         const std::optional<double>& velocity, const std::string& model,
                         const std::string& what);

using config::CaseFingerprint;  // What fixes the result of a run from a case (config/case.h).

// Text the user gives: "-4,0,4", "-4:16:2" (from:to:step, inclusive) or a mix "-4:4:2,6,8".
std::vector<double> ParseAlphaList(const std::string& text);
// The same list grammar for another flag: InputError(flag, "\"X\" in \"TEXT\" is not WHAT") for
// an entry that is not a number of magnitude at most max_abs.
std::vector<double> ParseNumberList(const std::string& text, const std::string& flag, const std::string& what,
                                    double max_abs);
// from, from + step, ..., to (inclusive within 1e-9 step).
std::vector<double> VelocityList(double from, double to, double step);
// The whole contents of a file (InputError naming it if it cannot be read).
std::string ReadTextFile(const std::string& path);

// lco spot-check's flags and the command (lco branch --spot-check calls it on its own folder).
struct SpotFlags {
  std::string branch, points, at, out, add_to_training;
  spot::SpotCheckOptions options;
  bool no_plots = false;
};
int SpotCheck(const SpotFlags& f);

// Commands register themselves: the callback set on the subcommand runs it (CLI11 calls it after
// parsing), returning the exit code through *exit_code.
void AddSimulateCommand(CLI::App& app, int* exit_code);  // simulate.cc
void AddScanCommand(CLI::App& app, int* exit_code);      // scan.cc
void AddBranchCommand(CLI::App& app, int* exit_code);    // branch.cc
void AddInfoCommand(CLI::App& app, int* exit_code);      // info.cc
void AddKeysCommand(CLI::App& app, int* exit_code);      // keys.cc
void AddFitCamCommand(CLI::App& app, int* exit_code);    // fit_cam.cc
void AddCfdCommands(CLI::App& app, int* exit_code);      // cfd_grid.cc, cfd_polar.cc, cfd_forced.cc
void AddCfdGridCommand(CLI::App* cfd, int* exit_code);
void AddCfdPolarCommand(CLI::App* cfd, int* exit_code);
void AddCfdForcedCommand(CLI::App* cfd, int* exit_code);
void AddCoupleCommand(CLI::App& app, int* exit_code);    // couple.cc
void AddTrainCommands(CLI::App& app, int* exit_code);    // train.cc (lco train ...)
void AddTrainDesignCommand(CLI::App* train, int* exit_code);  // train_design.cc
void AddTrainRunCommand(CLI::App* train, int* exit_code);     // train_run.cc
void AddTrainImportCommand(CLI::App* train, int* exit_code);  // train_import.cc
void AddTrainFromRunCommand(CLI::App* train, int* exit_code);  // train_from_run.cc
void AddRomCommands(CLI::App& app, int* exit_code);      // rom.cc (lco rom fit, validate, info)
void AddSweepCommand(CLI::App& app, int* exit_code);     // sweep.cc (lco sweep, export, status)
void AddSpotCheckCommand(CLI::App& app, int* exit_code); // spot_check.cc

}  // namespace lcokit::cli
