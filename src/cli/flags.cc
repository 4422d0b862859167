// Flags and their text, shared by the commands.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_internal.h"
#include "lcokit/config/setup.h"
#include "lcokit/core/version.h"

namespace lcokit::cli {

void MarchFlags::Add(CLI::App* app, bool with_velocity, bool analytic_flags) {
  if (with_velocity) app->add_option("--velocity", velocity, "Free-stream velocity U, m/s (flow.velocity)");
  if (analytic_flags)
    app->add_option("--aero", aero,
                    "Aerodynamic model: quasi-steady | theodorsen | none | rom:FILE (aero.model)");
  app->add_option("--structure", structure,
                  "Structure: nonlinear | linear | linear-stiffness (simulation.structure)");
  app->add_option("--damping", damping, "Damping: all | coulomb | viscous | none (simulation.damping)");
  if (analytic_flags) app->add_option("--integrator", integrator, "cvode | dopri5 (simulation.integrator)");
  app->add_option("--h0", h0, "Initial plunge, m (simulation.h0; default -0.02)");
  app->add_option("--alpha0", alpha0, "Initial pitch, rad (simulation.alpha0; default 0)");
  app->add_option("--t-end", t_end, "End time, s (simulation.t_end)");
  app->add_option("--set", set, "Override any case key: KEY=VALUE (repeatable)");
  app->add_flag("--no-plots", no_plots, "Skip the PNG plots (batch use)");
}

std::vector<config::Override> MarchFlags::Overrides() const {
  std::vector<config::Override> o = SetOverrides(set);
  // Typed values (a given nan reaches the case's validation and is rejected there).
  auto number = [&o](const char* key, const char* flag, const std::optional<double>& v) {
    if (v) o.push_back(config::Override::Number(key, *v, flag));
  };
  auto word = [&o](const char* key, const char* flag, const std::string& v) {
    if (!v.empty()) o.push_back(config::Override::Word(key, v, flag));
  };
  number("flow.velocity", "--velocity", velocity);
  number("simulation.h0", "--h0", h0);
  number("simulation.alpha0", "--alpha0", alpha0);
  number("simulation.t_end", "--t-end", t_end);
  word("aero.model", "--aero", aero);
  word("simulation.structure", "--structure", structure);
  word("simulation.damping", "--damping", damping);
  word("simulation.integrator", "--integrator", integrator);
  return o;
}

void PrintWarnings(const config::Case& c) {
  for (const std::string& w : c.warnings) std::cerr << "lco: warning: " << w << "\n";
}

void PrintRomEnvelopeNote(const std::string& note) {
  if (!note.empty()) std::cerr << "lco: warning: " << note << "\n";
}

std::vector<config::Override> SetOverrides(const std::vector<std::string>& set) {
  std::vector<config::Override> o;
  for (const auto& s : set) o.push_back(config::Override::FromSet(s));
  return o;
}

config::Case LoadCfdCase(const std::string& path, const std::vector<std::string>& set,
                         const std::optional<double>& velocity, const std::string& model,
                         const std::string& what) {
  std::vector<config::Override> overrides = SetOverrides(set);
  if (velocity) overrides.push_back(config::Override::Number("flow.velocity", *velocity, "--velocity"));
  if (!model.empty()) overrides.push_back(config::Override::Word("cfd.model", model, "--model"));
  config::Case c = config::LoadCase(path, overrides);
  config::RequirePositiveVelocity(c, what);
  return c;
}

std::vector<double> ParseAlphaList(const std::string& text) {
  return ParseNumberList(text, "--alpha", "an angle in degrees within [-90, 90]", 90.0);
}

std::vector<double> ParseNumberList(const std::string& text, const std::string& flag, const std::string& what,
                                    double max_abs) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  auto number = [&](const std::string& s) {
    size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || !std::isfinite(v) || std::abs(v) > max_abs) {
      throw InputError(flag, fmt::format("\"{}\" in \"{}\" is not {}", s, text, what));
    }
    return v;
  };
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw InputError(flag, fmt::format("\"{}\" has an empty entry", text));
    const auto c1 = item.find(':');
    if (c1 == std::string::npos) {
      out.push_back(number(item));
      continue;
    }
    const auto c2 = item.find(':', c1 + 1);
    if (c2 == std::string::npos)
      throw InputError(flag, fmt::format("\"{}\": a range is from:to:step", item));
    const double a = number(item.substr(0, c1)), b = number(item.substr(c1 + 1, c2 - c1 - 1)),
                 h = number(item.substr(c2 + 1));
    if (!(h > 0.0) || b < a || (b - a) / h > 1000) {
      throw InputError(flag, fmt::format("\"{}\": need from <= to and a positive step (at most 1000 values)", item));
    }
    for (int k = 0; a + k * h <= b + 1e-9 * h; ++k) out.push_back(a + k * h);
  }
  if (out.empty()) throw InputError(flag, "no value given");
  return out;
}

std::vector<double> VelocityList(double from, double to, double step) {
  if (!std::isfinite(from) || !std::isfinite(to) || from < 0.0 || to < from) {
    throw InputError("--from/--to", fmt::format("{} .. {}: need 0 <= from <= to", from, to));
  }
  if (!(step > 0.0) || !std::isfinite(step)) {
    throw InputError("--step", fmt::format("{}: must be positive", step));
  }
  const long n = static_cast<long>(std::floor((to - from) / step + 1e-9)) + 1;
  if (n > 100000) throw InputError("--step", fmt::format("{} gives {} velocities (max 100000)", step, n));
  std::vector<double> v;
  for (long i = 0; i < n; ++i) v.push_back(from + i * step);
  return v;
}

std::string ReadTextFile(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace lcokit::cli
