// lco info: the case as understood.
#include <iostream>

#include "cli_internal.h"
#include "lcokit/io/case_report.h"

namespace lcokit::cli {

void AddInfoCommand(CLI::App& app, int* exit_code) {
  struct InfoFlags {
    std::string case_path;
    std::vector<std::string> set;
    std::string aero;
  };
  auto f = std::make_shared<InfoFlags>();
  CLI::App* cmd = app.add_subcommand("info", "Print the case as understood, with units, "
                                             "derived quantities and in-vacuo modes");
  cmd->add_option("case", f->case_path, "Case file (TOML)")->required();
  cmd->add_option("--aero", f->aero,
                  "Aerodynamic model: quasi-steady | theodorsen | none | rom:FILE (aero.model)");
  cmd->add_option("--set", f->set, "Override any case key: KEY=VALUE (repeatable)");
  cmd->callback([f, exit_code]() {
    std::vector<config::Override> overrides = SetOverrides(f->set);
    if (!f->aero.empty())
      overrides.push_back(config::Override::Word("aero.model", f->aero, "--aero"));
    const config::Case c = config::LoadCase(f->case_path, overrides);
    io::ReportCase(std::cout, c);
    PrintWarnings(c);
    *exit_code = 0;
  });
}

}  // namespace lcokit::cli
