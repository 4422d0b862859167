// The case file: a TOML description of one aeroelastic system and how to run it, parsed and
// validated at the edge into the library's own Options structs.
//
// One schema (Schema(), src/config/case.cc) lists every key once, with its unit, default, range,
// help text and the field it sets: the README's key table (`lco keys --markdown`), `lco info`,
// the parser and the fingerprint of a run are all made from it.
//
// Validation is complete before anything runs: an unknown key is an error with a "did you mean"
// hint; a missing required key, a value outside its range (non-positive masses, values far
// outside any physical range), a NaN or an infinite value, an unknown name of a choice is an
// error naming the key. Errors are InputError("FILE:KEY", ...), or the flag or --set that gave
// the value.
#pragma once

#include "lcokit/core/checkpoint_file.h"

#include <Eigen/Dense>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "lcokit/aero/aero_model.h"
#include "lcokit/aero/rom_model.h"
#include "lcokit/aero/theodorsen.h"
#include "lcokit/cfd/grid.h"
#include "lcokit/cfd/naca.h"
#include "lcokit/cfd/solver.h"
#include "lcokit/cfd/time_mean.h"
#include "lcokit/coupling/aeroelastic_system.h"
#include "lcokit/coupling/partitioned.h"
#include "lcokit/march/integrator.h"
#include "lcokit/structure/nata_structure.h"

namespace lcokit::config {

struct FlowSettings {
  double density = 0.0;                 // rho, kg/m^3 (required).
  double velocity = 0.0;                // U, m/s (required).
  double kinematic_viscosity = 1.5e-5;  // nu, m^2/s: air at 15 C (Reynolds number; CFD).
};

struct AeroSettings {
  // The analytic model (aero.model = quasi-steady | theodorsen | none) when no ROM is given.
  aero::AnalyticModel model = aero::AnalyticModel::kQuasiSteady;  // The seed's Fig. 12 model.
  // aero.model = rom:FILE: an identified ROM (aero/rom_model.h), read and checked with the case
  // (its file, its parameters, its elastic axis against structure.elastic_axis). `rom_path` is
  // FILE resolved: relative to the case file's folder when the case file gives it, to the working
  // directory when a flag or --set does. Null `rom`: the analytic `model`.
  std::filesystem::path rom_path;
  std::shared_ptr<const aero::RomFile> rom;
  std::string rom_checksum;  // Of the file's bytes (16 hex digits): part of the run's fingerprint.
  // 1/rad: thin-airfoil theory (of the analytic models; a ROM has its own).
  double lift_slope = 2.0 * M_PI;
  bool uses_rom() const { return rom != nullptr; }
  // The analytic model `m` instead of whatever the case gave (a ROM is dropped).
  void UseAnalytic(aero::AnalyticModel m) {
    model = m;
    rom_path.clear();
    rom.reset();
    rom_checksum.clear();
  }
};

struct SimulationSettings {
  double h0 = -0.02;    // Initial plunge, m (the paper's release).
  double alpha0 = 0.0;  // Initial pitch, rad.
  double t_end = 30.0;  // s: long enough for the NATA LCO to settle from the paper's release.
  // Method, tolerances, and the output interval 1 / simulation.output_rate.
  march::IntegratorOptions integrator;
  structure::StructureVariant structure = structure::StructureVariant::kNonlinear;
  structure::DampingVariant damping = structure::DampingVariant::kAll;
  double output_rate() const { return 1.0 / integrator.output_interval; }  // Hz.
};

// The embedded flow solver (keys under cfd.).
struct CfdSettings {
  cfd::Naca4 airfoil;        // The section of the grid (cfd.airfoil).
  cfd::GridOptions grid;     // The seed's 300 x 40 C-grid; its chord is 2 b.
  cfd::SolverOptions solver;  // Model, CFL, beta, limiter, stall control, convergence.
  // Moment reference, chords aft of the leading edge: the elastic axis (1 + a) / 2 by default
  // (and the pitch axis of forced and coupled runs).
  double moment_reference = 0.3;
  // Time-accurate runs (lco cfd forced, lco couple): physical steps per cycle of a harmonic
  // motion or the step itself (s; 0: from steps_per_cycle or a motion file's spacing), the inner
  // pseudo-time iterations (dt is set per run), the checkpoint interval (steps).
  int steps_per_cycle = 100;
  double time_step = 0.0;
  // 30 inner iterations (not DualTimeOptions' 50): the seed-grid forced and coupled runs converge
  // their inner drop in 4-10, and 30 bounds a step that does not.
  cfd::DualTimeOptions dual = [] {
    cfd::DualTimeOptions d;
    d.max_inner = 30;
    return d;
  }();
  int checkpoint_every = 20;
  // The time-accurate fallback of lco cfd polar (its max_inner and inner_drop are dual's).
  cfd::TimeMeanOptions unsteady;
};

// Strongly coupled runs (lco couple; keys under coupling.).
struct CouplingSettings {
  int steps_per_cycle = 100;  // Of the highest in-vacuo mode, when time_step is 0.
  double time_step = 0.0;     // s; 0: from steps_per_cycle.
  // Tolerance, sub-iterations and relaxation (dt, chord and velocity are set per run).
  coupling::CouplingOptions options;
  int checkpoint_every = 50;  // Steps (and at least once a minute).
};

struct Case {
  std::string source;        // File name as given (for messages).
  std::string name;          // case.name (default: the file's stem).
  std::string description;   // case.description
  structure::Parameters structure;
  bool inertia_from_eq3 = false;  // I_EA computed from structure.inertia_wing_cam_cg (Eq. 3).
  FlowSettings flow;
  AeroSettings aero;
  SimulationSettings simulation;
  CfdSettings cfd;
  CouplingSettings coupling;
  // What the case allows but an engineer should know (e.g. a stiffness polynomial that turns
  // negative inside the release range); the commands print them on stderr.
  std::vector<std::string> warnings;
  // Where each overridden key was set ("--velocity", "--set flow.velocity"); see WhereOf.
  std::map<std::string, std::string> origins;
};

// Where the value of `key` came from, for messages: the flag or --set that gave it, else
// "FILE:KEY".
std::string WhereOf(const Case& c, const std::string& key);

// One documented key of the schema.
struct KeyInfo {
  std::string key;          // "structure.total_mass"
  std::string unit;         // "kg"
  std::string description;  // One line (also what a "required key is missing" names).
  bool required = false;
  std::string default_text;  // The default as a value ("0.3"), or how it is derived.
  std::string range;         // Accepted values: "> 0", "(0, 1e6]", "euler | sa | ...".
  std::string doc;           // More for the README table, may be empty.
};
const std::vector<KeyInfo>& Schema();
// The README's table of case keys (markdown), made from Schema().
std::string SchemaMarkdown();

// A change applied on top of the file. `assignment` is "KEY=VALUE" with VALUE a TOML value
// (number, array, quoted or bare string), from --set; a flag gives a typed value instead
// (Number, Word: `assignment` is then "KEY=VALUE" for messages only). `origin` names it in
// messages ("--set KEY", "--velocity").
struct Override {
  Override() = default;
  Override(std::string assignment_, std::string origin_,
           std::variant<std::monostate, double, std::string> value_ = {})
      : assignment(std::move(assignment_)), origin(std::move(origin_)), value(std::move(value_)) {}
  std::string assignment;
  std::string origin;
  std::variant<std::monostate, double, std::string> value;  // Typed (a flag), or text (--set).
  static Override FromSet(const std::string& assignment);  // origin "--set KEY"
  static Override Number(const std::string& key, double value, const std::string& origin);
  static Override Word(const std::string& key, const std::string& value, const std::string& origin);
  std::string key() const { return assignment.substr(0, assignment.find('=')); }
};

// Reads and validates a case with overrides applied in order. Throws InputError.
Case LoadCase(const std::filesystem::path& path, const std::vector<Override>& overrides = {});
// Same, from text; `source` names it in messages.
Case ParseCase(const std::string& text, const std::string& source,
               const std::vector<Override>& overrides = {});

// Closest known key to `key` for a "did you mean" hint, or empty.
std::string SuggestKey(const std::string& key);

// Every key with the value the case has for it, as text (exact: the shortest text that reads
// back to the same double): what
// determines a run's result, for the fingerprint of its checkpoints.
std::vector<std::pair<std::string, std::string>> ResolvedValues(const Case& c);
// The fingerprint of a run from the case (core/checkpoint_file.h): every ResolvedValues entry.
// Commands and studies add their own settings.
checkpoint::Fingerprint CaseFingerprint(const Case& c);
// The value of one key as `lco info` shows it (8 significant digits), or empty if unknown.
std::string ValueText(const Case& c, const std::string& key);

// Derived objects.
aero::SectionFlow SectionFlowOf(const Case& c);
// The case's aerodynamic model: the analytic one of aero.model, or its ROM (rom:FILE).
std::shared_ptr<const aero::AeroModel> MakeAeroModel(const Case& c);
// How outputs name the aerodynamic model: "quasi-steady", "theodorsen", "none" or "rom:FILE"
// (FILE as resolved, see AeroSettings::rom_path).
std::string AeroModelLabel(const Case& c);
structure::NataStructure MakeStructure(const Case& c);
// The aeroelastic system of the case (its structure variant, aerodynamic model and velocity):
// the one factory every command and study uses.
coupling::AeroelasticSystem MakeSystem(const Case& c);
// The release of the case (simulation.h0, simulation.alpha0) from rest.
Eigen::VectorXd ReleaseStateOf(const Case& c, const coupling::AeroelasticSystem& system);
march::IntegratorOptions IntegratorOptionsOf(const Case& c);

}  // namespace lcokit::config
