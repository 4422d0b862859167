#include "lcokit/cli/lco.h"

#include <algorithm>
#include <iostream>
#include <vector>

#include "cli_internal.h"
#include "lcokit/core/error.h"
#include "lcokit/core/version.h"
#include "lcokit/io/output_folder.h"

namespace lcokit::cli {
namespace {

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// A word that is no command where a command is needed (a typo such as "simulat", or "train
// desing"): the error names it and the nearest command, instead of CLI11's "A subcommand is
// required".
void CheckCommandName(CLI::App& app, int argc, char** argv) {
  CLI::App* level = &app;
  std::string path = "lco";
  for (int i = 1; i < argc && argv[i][0] != '-'; ++i) {
    const std::vector<CLI::App*> subs = level->get_subcommands({});
    if (subs.empty() || level->get_require_subcommand_min() == 0) return;
    const std::string word = argv[i];
    CLI::App* found = nullptr;
    std::string best, names;
    int best_distance = 1 << 30;
    for (CLI::App* sub : subs) {
      if (sub->get_name() == word) found = sub;
      const int d = EditDistance(word, sub->get_name());
      if (d < best_distance) {
        best_distance = d;
        best = sub->get_name();
      }
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (found == nullptr)
      throw InputError(path + " " + word, best_distance <= std::max<int>(2, word.size() / 3)
                                               ? "is not a command; did you mean " + path + " " + best + "?"
                                               : "is not a command (the commands: " + names + ")");
    level = found;
    path += " " + word;
  }
}

int Main(int argc, char** argv) {
  CLI::App app{"lco: limit-cycle oscillations of nonlinear aeroelastic systems (lcokit)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("lcokit ") + Version());
  int exit_code = -1;  // Set by the command that ran.
  AddSimulateCommand(app, &exit_code);
  AddInfoCommand(app, &exit_code);
  AddKeysCommand(app, &exit_code);
  AddScanCommand(app, &exit_code);
  AddBranchCommand(app, &exit_code);
  AddFitCamCommand(app, &exit_code);
  AddCfdCommands(app, &exit_code);
  AddCoupleCommand(app, &exit_code);
  AddTrainCommands(app, &exit_code);
  AddRomCommands(app, &exit_code);
  AddSweepCommand(app, &exit_code);
  AddSpotCheckCommand(app, &exit_code);
  CheckCommandName(app, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "lco: error: " << e.what() << " (see lco --help)\n";
    return 2;
  }
  return exit_code >= 0 ? exit_code : 2;
}

}  // namespace

int RunLco(int argc, char** argv) {
  io::SetCommandLine(argc, argv);
  try {
    return Main(argc, argv);
  } catch (const InputError& e) {
    std::cerr << "lco: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "lco: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lco: failed: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace lcokit::cli
