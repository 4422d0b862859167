#include "lcokit/config/case.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <optional>
#include <sstream>
#include <toml++/toml.h>
#include <tuple>

#include "lcokit/aero/rom_model.h"
#include "lcokit/aero/theodorsen.h"
#include "lcokit/core/checkpoint_file.h"
#include "lcokit/core/error.h"

namespace lcokit::config {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// aero.model = rom:FILE.
constexpr char kRomPrefix[] = "rom:";

// A value of a key: a number, a text (strings and choices) or a polynomial's coefficients.
using Value = std::variant<double, std::string, std::vector<double>>;

enum class Kind { kNumber, kInteger, kText, kChoice, kPolynomial, kInertia };

// Accepted numbers: [lo, hi] with open ends where said. `note` follows the complaint.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  std::string note;
};
Range Positive(double hi = kInf, std::string note = "") { return {0.0, hi, true, false, std::move(note)}; }
Range NonNegative(double hi = kInf, std::string note = "") { return {0.0, hi, false, false, std::move(note)}; }
Range Between(double lo, double hi, std::string note = "") { return {lo, hi, false, false, std::move(note)}; }
Range Fraction(std::string note = "") { return {0.0, 1.0, true, true, std::move(note)}; }  // (0, 1)

std::string G(double v) { return fmt::format("{:g}", v); }

std::string RangeText(const Range& r, Kind kind) {
  if (kind == Kind::kInteger) return fmt::format("whole number in [{}, {}]", G(r.lo), G(r.hi));
  if (r.lo == -kInf && r.hi == kInf) return "any finite number";
  if (r.hi == kInf) return fmt::format("{} {}", r.lo_open ? ">" : ">=", G(r.lo));
  if (r.lo == -kInf) return fmt::format("{} {}", r.hi_open ? "<" : "<=", G(r.hi));
  return fmt::format("{}{}, {}{}", r.lo_open ? "(" : "[", G(r.lo), G(r.hi), r.hi_open ? ")" : "]");
}

// One key: what it is, how it is checked, the field it sets and reads.
struct Spec {
  KeyInfo info;
  Kind kind = Kind::kNumber;
  Range range;
  std::vector<std::string> choices;
  // A choice that also accepts any text after this prefix (aero.model's "rom:" FILE).
  std::string prefix_choice;
  std::function<void(Case&, const Value&)> set;
  std::function<Value(const Case&)> get;
};

using NumberField = double& (*)(Case&);
using IntegerField = int& (*)(Case&);
using TextField = std::string& (*)(Case&);
using PolynomialField = std::vector<double>& (*)(Case&);

Spec Number(std::string key, std::string unit, std::string description, Range range,
            NumberField field, bool required = false, std::string doc = "") {
  Spec s{{std::move(key), std::move(unit), std::move(description), required, "", "", std::move(doc)},
         Kind::kNumber, std::move(range), {}, "", nullptr, nullptr};
  s.set = [field](Case& c, const Value& v) { field(c) = std::get<double>(v); };
  s.get = [field](const Case& c) { return Value(field(const_cast<Case&>(c))); };
  return s;
}

Spec Integer(std::string key, std::string unit, std::string description, double lo, double hi,
             IntegerField field, std::string doc = "") {
  Spec s{{std::move(key), std::move(unit), std::move(description), false, "", "", std::move(doc)},
         Kind::kInteger, Between(lo, hi), {}, "", nullptr, nullptr};
  s.set = [field](Case& c, const Value& v) { field(c) = static_cast<int>(std::get<double>(v)); };
  s.get = [field](const Case& c) { return Value(static_cast<double>(field(const_cast<Case&>(c)))); };
  return s;
}

Spec Text(std::string key, std::string description, TextField field) {
  Spec s{{std::move(key), "", std::move(description), false, "", "", ""}, Kind::kText, {}, {}, "",
         nullptr, nullptr};
  s.set = [field](Case& c, const Value& v) { field(c) = std::get<std::string>(v); };
  s.get = [field](const Case& c) { return Value(field(const_cast<Case&>(c))); };
  return s;
}

// A key naming one value of the enum E, the names those of ToString(E).
template <typename E>
Spec Choice(std::string key, std::string description, std::vector<E> values, E& (*field)(Case&),
            std::string doc = "") {
  Spec s{{std::move(key), "", std::move(description), false, "", "", std::move(doc)}, Kind::kChoice,
         {}, {}, "", nullptr, nullptr};
  for (E e : values) s.choices.push_back(ToString(e));
  s.set = [field, values](Case& c, const Value& v) {
    for (E e : values)
      if (ToString(e) == std::get<std::string>(v)) field(c) = e;
  };
  s.get = [field](const Case& c) { return Value(ToString(field(const_cast<Case&>(c)))); };
  return s;
}

Spec Polynomial(std::string key, std::string unit, std::string description, PolynomialField field) {
  Spec s{{std::move(key), std::move(unit), std::move(description), true, "", "", ""},
         Kind::kPolynomial, Positive(1e12), {}, "", nullptr, nullptr};
  s.set = [field](Case& c, const Value& v) { field(c) = std::get<std::vector<double>>(v); };
  s.get = [field](const Case& c) { return Value(field(const_cast<Case&>(c))); };
  return s;
}

// The schema: every key once, in the order they are read (and documented).
const std::vector<Spec>& Specs() {
  using structure::DampingVariant;
  using structure::StructureVariant;
  static const std::vector<Spec> specs = [] {
    std::vector<Spec> v;
    v.push_back(Text("case.name", "Short name of the case", [](Case& c) -> std::string& { return c.name; }));
    v.back().info.default_text = "the file's name";
    v.push_back(Text("case.description", "What the case is", [](Case& c) -> std::string& { return c.description; }));
    v.back().info.default_text = "empty";
    v.push_back(Number("structure.total_mass", "kg", "m_t: everything that plunges", Positive(1e5),
                       [](Case& c) -> double& { return c.structure.total_mass; }, true));
    v.push_back(Number("structure.wing_mass", "kg", "m_w: the wing", NonNegative(1e5),
                       [](Case& c) -> double& { return c.structure.wing_mass; }, true));
    v.push_back(Number("structure.cam_mass", "kg", "m_c: the cam", NonNegative(1e5),
                       [](Case& c) -> double& { return c.structure.cam_mass; }, true));
    v.push_back(Number("structure.semichord", "m", "b", Positive(100.0),
                       [](Case& c) -> double& { return c.structure.semichord; }, true));
    v.push_back(Number("structure.span", "m", "wetted span", Positive(1000.0),
                       [](Case& c) -> double& { return c.structure.span; }, true));
    v.push_back(Number("structure.elastic_axis", "semichords", "a: midchord to elastic axis, + aft",
                       Between(-10.0, 10.0), [](Case& c) -> double& { return c.structure.elastic_axis; }, true));
    v.push_back(Number("structure.cg_offset", "semichords", "x_alpha: elastic axis to wing cg, + aft",
                       Between(-100.0, 100.0), [](Case& c) -> double& { return c.structure.cg_offset; }, true));
    v.push_back(Number("structure.cam_offset", "semichords", "r_c: elastic axis to cam",
                       Between(-1000.0, 1000.0), [](Case& c) -> double& { return c.structure.cam_offset; }));
    // The inertia: one of two keys (read together, Finish below).
    Spec ea{{"structure.inertia_ea", "kg m^2", "I_EA about the elastic axis (or give inertia_wing_cam_cg)", false,
             "", "", "required unless inertia_wing_cam_cg is given"},
            Kind::kInertia, Positive(1e5), {}, "", nullptr, nullptr};
    ea.get = [](const Case& c) { return Value(c.structure.inertia_ea); };
    ea.info.default_text = "from inertia_wing_cam_cg";
    v.push_back(ea);
    Spec cg{{"structure.inertia_wing_cam_cg", "kg m^2", "I_wcg + I_ccg; I_EA then by Eq. 3", false, "",
             "", "instead of inertia_ea"},
            Kind::kInertia, Positive(1e5), {}, "", nullptr, nullptr};
    cg.info.default_text = "-";
    v.push_back(cg);
    v.push_back(Polynomial("structure.plunge_stiffness", "N/m^(i+1)",
                           "k_h(h) coefficients [k0, k1, ...] or {k0, normalized}",
                           [](Case& c) -> std::vector<double>& { return c.structure.plunge_stiffness; }));
    v.push_back(Polynomial("structure.pitch_stiffness", "N m/rad^(i+1)",
                           "k_alpha(alpha) coefficients [k0, k1, ...] or {k0, normalized}",
                           [](Case& c) -> std::vector<double>& { return c.structure.pitch_stiffness; }));
    v.push_back(Number("structure.plunge_damping", "kg/s", "c_h viscous", NonNegative(1e6),
                       [](Case& c) -> double& { return c.structure.plunge_damping; }));
    v.push_back(Number("structure.pitch_damping", "kg m^2/s", "c_alpha viscous", NonNegative(1e4),
                       [](Case& c) -> double& { return c.structure.pitch_damping; }));
    v.push_back(Number("structure.plunge_friction", "-", "mu_h: Coulomb force mu_h m_t g", NonNegative(10.0),
                       [](Case& c) -> double& { return c.structure.plunge_friction; }));
    v.push_back(Number("structure.pitch_friction", "-", "mu_alpha: Coulomb moment mu_alpha M_f", NonNegative(10.0),
                       [](Case& c) -> double& { return c.structure.pitch_friction; }));
    v.push_back(Number("structure.friction_moment", "N m", "M_f (not given in the paper)", NonNegative(1e6),
                       [](Case& c) -> double& { return c.structure.friction_moment; }, false,
                       "0 in the shipped case"));
    v.push_back(Number("structure.friction_smoothing", "m/s, rad/s", "eps of the Coulomb law tanh(v/eps)",
                       Positive(10.0), [](Case& c) -> double& { return c.structure.friction_smoothing; }));
    v.push_back(Number("structure.gravity", "m/s^2", "g for the plunge friction force", Positive(1000.0),
                       [](Case& c) -> double& { return c.structure.gravity; }));
    v.push_back(Number("flow.density", "kg/m^3", "rho", Positive(1e4),
                       [](Case& c) -> double& { return c.flow.density; }, true));
    v.push_back(Number("flow.velocity", "m/s", "U free stream", NonNegative(1e4),
                       [](Case& c) -> double& { return c.flow.velocity; }, true));
    v.push_back(Number("flow.kinematic_viscosity", "m^2/s", "nu", Positive(1.0),
                       [](Case& c) -> double& { return c.flow.kinematic_viscosity; }, false,
                       "Reynolds number U 2b / nu of the flow solver"));
    Spec model = Choice("aero.model", "aerodynamic model",
                        std::vector{aero::AnalyticModel::kQuasiSteady, aero::AnalyticModel::kTheodorsen,
                                    aero::AnalyticModel::kNone},
                        +[](Case& c) -> aero::AnalyticModel& { return c.aero.model; },
                        "quasi-steady Theodorsen, unsteady Theodorsen (Jones-Wagner states), none "
                        "(in vacuo), or rom:FILE, an identified ROM (*.rom.json), FILE relative to "
                        "the case file's folder (to the working directory from --aero or --set)");
    model.prefix_choice = kRomPrefix;
    model.set = [](Case& c, const Value& x) {
      const std::string& text = std::get<std::string>(x);
      if (text.rfind(kRomPrefix, 0) == 0) {
        // Resolved and read in Finish.
        c.aero.rom_path = text.substr(std::string(kRomPrefix).size());
      } else {
        c.aero.UseAnalytic(aero::ParseAnalyticModel(text));
      }
    };
    model.get = [](const Case& c) { return Value(AeroModelLabel(c)); };
    v.push_back(model);
    v.push_back(Number("aero.lift_slope", "1/rad", "dCL/dalpha of the circulatory lift", Positive(100.0),
                       [](Case& c) -> double& { return c.aero.lift_slope; }, false,
                       "of the analytic models (a ROM has its own)"));
    v.push_back(Number("simulation.h0", "m", "initial plunge (release from rest)", Between(-10.0, 10.0),
                       [](Case& c) -> double& { return c.simulation.h0; }, false, "the paper's release"));
    v.push_back(Number("simulation.alpha0", "rad", "initial pitch", {-1.0, 1.0, true, true, ""},
                       [](Case& c) -> double& { return c.simulation.alpha0; }));
    v.push_back(Number("simulation.t_end", "s", "end of the record", Positive(1e7),
                       [](Case& c) -> double& { return c.simulation.t_end; }));
    v.push_back(Choice("simulation.integrator", "time integrator",
                       std::vector{march::Method::kCvodeBdf, march::Method::kDormandPrince},
                       +[](Case& c) -> march::Method& { return c.simulation.integrator.method; },
                       "cvode: BDF, exact Jacobian; dopri5: Odeint's Dormand-Prince"));
    v.push_back(Number("simulation.relative_tolerance", "-", "integrator local error, relative", Fraction(),
                       [](Case& c) -> double& { return c.simulation.integrator.relative_tolerance; }));
    v.push_back(Number("simulation.absolute_tolerance", "-", "integrator local error, absolute", Positive(1.0),
                       [](Case& c) -> double& { return c.simulation.integrator.absolute_tolerance; }));
    Spec rate = Number("simulation.output_rate", "Hz", "history samples per second", Positive(1e7),
                       [](Case& c) -> double& { return c.simulation.integrator.output_interval; });
    rate.set = [](Case& c, const Value& x) { c.simulation.integrator.output_interval = 1.0 / std::get<double>(x); };
    rate.get = [](const Case& c) { return Value(c.simulation.output_rate()); };
    v.push_back(rate);
    v.push_back(Choice("simulation.structure", "structural model",
                       std::vector{StructureVariant::kNonlinear, StructureVariant::kLinear,
                                   StructureVariant::kLinearStiffness},
                       +[](Case& c) -> StructureVariant& { return c.simulation.structure; },
                       "linear: k_h0, k_alpha0 and linearised kinematics; linear-stiffness: "
                       "constant stiffness, nonlinear kinematics"));
    v.push_back(Choice("simulation.damping", "damping kept",
                       std::vector{DampingVariant::kAll, DampingVariant::kCoulomb, DampingVariant::kViscous,
                                   DampingVariant::kNone},
                       +[](Case& c) -> DampingVariant& { return c.simulation.damping; },
                       "coulomb: friction only; viscous: c_h, c_alpha only; none: neither"));
    Spec airfoil = Text("cfd.airfoil", "NACA 4-digit section, e.g. \"0015\"",
                        [](Case& c) -> std::string& { return c.cfd.airfoil.code; });
    airfoil.info.doc = "the section of the flow grid (lco cfd grid)";
    v.push_back(airfoil);
    v.push_back(Choice("cfd.model", "flow model of the flow solver",
                       std::vector{cfd::TurbulenceModel::kEuler, cfd::TurbulenceModel::kLaminar,
                                   cfd::TurbulenceModel::kSpalartAllmaras, cfd::TurbulenceModel::kSst,
                                   cfd::TurbulenceModel::kKEpsilon},
                       +[](Case& c) -> cfd::TurbulenceModel& { return c.cfd.solver.model; },
                       "sa: Spalart-Allmaras, sst: k-omega SST, ke: Chien's k-epsilon"));
    v.push_back(Integer("cfd.ni", "cells", "grid cells around the C (wake + airfoil + wake)", 8, 100000,
                        [](Case& c) -> int& { return c.cfd.grid.ni; }, "the seed's grid"));
    v.push_back(Integer("cfd.nj", "cells", "grid cells from the wall to the far field", 4, 100000,
                        [](Case& c) -> int& { return c.cfd.grid.nj; }));
    v.push_back(Integer("cfd.airfoil_cells", "cells", "grid cells on the airfoil", 4, 100000,
                        [](Case& c) -> int& { return c.cfd.grid.airfoil_cells; },
                        "even, less than ni, ni - airfoil_cells even"));
    v.push_back(Number("cfd.farfield", "chords", "far-field radius", {1.0, 1e4, true, false, ""},
                       [](Case& c) -> double& { return c.cfd.grid.farfield; }));
    v.push_back(Number("cfd.wall_spacing", "chords", "first cell height at the wall", Fraction(),
                       [](Case& c) -> double& { return c.cfd.grid.wall_spacing; }));
    Spec cfl = Number("cfd.cfl", "-", "largest pseudo-time CFL number", Positive(1e6),
                      [](Case& c) -> double& { return c.cfd.solver.cfl_max; }, false,
                      "ramped up from 5 over 100 iterations");
    cfl.set = [](Case& c, const Value& x) {
      c.cfd.solver.cfl_max = std::get<double>(x);
      c.cfd.solver.cfl_start = std::min(cfd::SolverOptions{}.cfl_start, c.cfd.solver.cfl_max);
    };
    v.push_back(cfl);
    v.push_back(Number("cfd.beta", "-", "artificial-compressibility parameter (beta / U^2)", Positive(1e4),
                       [](Case& c) -> double& { return c.cfd.solver.beta; }));
    v.push_back(Choice("cfd.limiter", "limiter of the MUSCL reconstruction",
                       std::vector{cfd::Limiter::kNone, cfd::Limiter::kVanAlbada, cfd::Limiter::kVanLeer,
                                   cfd::Limiter::kMinmod},
                       +[](Case& c) -> cfd::Limiter& { return c.cfd.solver.muscl.limiter; },
                       "none: kappa = 1/3; van-albada: the smooth CFL3D form"));
    v.push_back(Choice("cfd.stall_control", "what a stalled residual does to the CFL ceiling",
                       std::vector{cfd::StallControl::kAuto, cfd::StallControl::kJudged,
                                   cfd::StallControl::kEveryStall, cfd::StallControl::kOff},
                       +[](Case& c) -> cfd::StallControl& { return c.cfd.solver.stall_control; },
                       "judged: an oscillating stall halves it, a cut that does not help is undone; "
                       "every-stall: every stall halves it, down to 5; auto: off for Euler, "
                       "every-stall for k-eps, judged otherwise"));
    v.push_back(Integer("cfd.max_iterations", "-", "pseudo-time iteration budget per steady point", 1, 1e7,
                        [](Case& c) -> int& { return c.cfd.solver.max_iterations; }));
    v.push_back(Number("cfd.residual_drop", "-", "convergence: RMS residual drop of every equation",
                       Fraction("a drop, e.g. 1e-6"), [](Case& c) -> double& { return c.cfd.solver.residual_drop; }));
    v.push_back(Number("cfd.load_tolerance", "-", "convergence: CL, CD, CM change over the last 50 iterations",
                       Positive(1.0), [](Case& c) -> double& { return c.cfd.solver.load_tolerance; }));
    v.push_back(Integer("cfd.steps_per_cycle", "-", "physical time steps per cycle of a harmonic forced motion",
                        8, 100000, [](Case& c) -> int& { return c.cfd.steps_per_cycle; }));
    v.push_back(Number("cfd.time_step", "s", "physical time step of a forced motion from a file (default: the file's spacing)",
                       Positive(1e3), [](Case& c) -> double& { return c.cfd.time_step; }));
    v.back().info.default_text = "from steps_per_cycle";
    Spec inner = Integer("cfd.max_inner", "-", "pseudo-time iterations per physical step, at most", 1, 100000,
                         [](Case& c) -> int& { return c.cfd.dual.max_inner; },
                         "per sub-iteration in lco couple");
    inner.set = [](Case& c, const Value& x) {
      c.cfd.dual.max_inner = c.cfd.unsteady.max_inner = static_cast<int>(std::get<double>(x));
    };
    v.push_back(inner);
    Spec drop = Number("cfd.inner_drop", "-", "inner convergence: residual drop per physical step",
                       Fraction("a drop, e.g. 1e-2"), [](Case& c) -> double& { return c.cfd.dual.inner_drop; },
                       false, "from a start extrapolated in time");
    drop.set = [](Case& c, const Value& x) { c.cfd.dual.inner_drop = c.cfd.unsteady.inner_drop = std::get<double>(x); };
    v.push_back(drop);
    v.push_back(Integer("cfd.checkpoint_every", "-", "physical steps between checkpoints of a forced run", 1, 1e8,
                        [](Case& c) -> int& { return c.cfd.checkpoint_every; }));
    v.push_back(Number("cfd.unsteady_time", "c/U", "time-accurate fallback of a polar point that does not converge: marched time",
                       Positive(1e6), [](Case& c) -> double& { return c.cfd.unsteady.time; }));
    v.push_back(Number("cfd.unsteady_transient", "c/U", "time-accurate fallback: start discarded before averaging",
                       NonNegative(1e6), [](Case& c) -> double& { return c.cfd.unsteady.transient; }));
    v.push_back(Number("cfd.unsteady_time_step", "c/U", "time-accurate fallback: physical time step", Positive(1e3),
                       [](Case& c) -> double& { return c.cfd.unsteady.dt; }));
    v.push_back(Number("cfd.unsteady_settle_tolerance", "-",
                       "time-accurate fallback: largest difference of the half-window means of CL, CD, CM",
                       Positive(1e3), [](Case& c) -> double& { return c.cfd.unsteady.settle_tolerance; }));
    v.push_back(Number("cfd.moment_reference", "chords",
                       "moment reference point aft of the leading edge (default: the elastic axis)",
                       Between(-100.0, 100.0), [](Case& c) -> double& { return c.cfd.moment_reference; },
                       false, "and the pitch axis of forced and coupled runs"));
    v.back().info.default_text = "the elastic axis, (1 + a) / 2";
    v.push_back(Integer("coupling.steps_per_cycle", "-", "coupled time steps per period of the highest in-vacuo mode",
                        8, 100000, [](Case& c) -> int& { return c.coupling.steps_per_cycle; }));
    v.push_back(Number("coupling.time_step", "s", "coupled physical time step (default: from steps_per_cycle)",
                       Positive(1e3), [](Case& c) -> double& { return c.coupling.time_step; }));
    v.back().info.default_text = "from steps_per_cycle";
    v.push_back(Number("coupling.tolerance", "-", "interface residual at which a coupled step is accepted",
                       Positive(1.0), [](Case& c) -> double& { return c.coupling.options.tolerance; }));
    v.push_back(Integer("coupling.max_subiterations", "-", "sub-iterations per coupled step, at most", 1, 1000,
                        [](Case& c) -> int& { return c.coupling.options.max_subiterations; }));
    v.push_back(Number("coupling.relaxation", "-", "first relaxation factor of each step (Aitken after), in (0, 1]",
                       {0.0, 1.0, true, false, ""},
                       [](Case& c) -> double& { return c.coupling.options.initial_relaxation; }));
    v.push_back(Integer("coupling.checkpoint_every", "-", "coupled steps between checkpoints", 1, 1e8,
                        [](Case& c) -> int& { return c.coupling.checkpoint_every; }, "and at least once a minute"));
    // Defaults and ranges as text, from a default case.
    const Case defaults;
    for (Spec& s : v) {
      if (s.kind == Kind::kNumber || s.kind == Kind::kInteger || s.kind == Kind::kInertia)
        s.info.range = RangeText(s.range, s.kind);
      if (s.kind == Kind::kPolynomial) s.info.range = "k0 in " + RangeText(s.range, s.kind);
      if (s.kind == Kind::kChoice) {
        for (const auto& c : s.choices) s.info.range += (s.info.range.empty() ? "" : " | ") + c;
        if (!s.prefix_choice.empty()) s.info.range += " | " + s.prefix_choice + "FILE";
      }
      if (!s.info.default_text.empty() || s.info.required || !s.get) continue;
      const Value d = s.get(defaults);
      if (const double* x = std::get_if<double>(&d)) s.info.default_text = G(*x);
      if (const std::string* x = std::get_if<std::string>(&d)) s.info.default_text = *x;
    }
    return v;
  }();
  return specs;
}

const Spec* FindSpec(const std::string& key) {
  for (const Spec& s : Specs()) {
    if (s.info.key == key) return &s;
  }
  return nullptr;
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string Last(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string FormatValue(const toml::node& node) {
  std::ostringstream os;
  if (auto v = node.as_floating_point()) {
    os << v->get();
  } else if (auto i = node.as_integer()) {
    os << i->get();
  } else if (auto s = node.as_string()) {
    os << '"' << s->get() << '"';
  } else if (auto a = node.as_array()) {
    os << *a;
  } else if (auto t = node.as_table()) {
    os << *t;
  } else if (auto b = node.as_boolean()) {
    os << (b->get() ? "true" : "false");
  } else {
    os << "(a date or time)";
  }
  return os.str();
}

// The parse state: the document, where each value came from.
class Parser {
 public:
  Parser(std::string source, toml::table table, std::map<std::string, std::string> overridden)
      : source_(std::move(source)), table_(std::move(table)), overridden_(std::move(overridden)) {}

  std::string Where(const std::string& key) const {
    const auto it = overridden_.find(key);
    if (it != overridden_.end()) return it->second;
    // A table created by an override (--set flwo.velocity=3 makes [flwo]): blame the override.
    for (const auto& [k, origin] : overridden_) {
      if (k.rfind(key + ".", 0) == 0) return origin;
    }
    return source_ + ":" + key;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(Where(key), what);
  }

  void CheckUnknownKeys() const { Walk(table_, ""); }
  const toml::node* Node(const std::string& key) const { return table_.at_path(key).node(); }
  bool Has(const std::string& key) const { return Node(key) != nullptr; }
  bool IsOverridden(const std::string& key) const { return overridden_.count(key) > 0; }

  // The value of a number key, checked against its range; nullopt if absent (and not required).
  std::optional<double> Number(const Spec& spec) const {
    const std::string& key = spec.info.key;
    const toml::node* node = Node(key);
    if (node == nullptr) {
      if (spec.info.required) Fail(key, "required key is missing (" + spec.info.description + ")");
      return std::nullopt;
    }
    double value = 0.0;
    if (auto f = node->as_floating_point()) {
      value = f->get();
    } else if (auto i = node->as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      Fail(key, FormatValue(*node) + " is not a number" + Unit(spec));
    }
    CheckRange(spec, value);
    return value;
  }

  std::optional<std::string> String(const Spec& spec) const {
    const std::string& key = spec.info.key;
    const toml::node* node = Node(key);
    if (node == nullptr) {
      if (spec.info.required) Fail(key, "required key is missing");
      return std::nullopt;
    }
    auto s = node->as_string();
    if (!s) Fail(key, FormatValue(*node) + " is not a string");
    const std::string value = s->get();
    const bool prefixed = !spec.prefix_choice.empty() && value.rfind(spec.prefix_choice, 0) == 0;
    if (!spec.choices.empty() && !prefixed &&
        std::find(spec.choices.begin(), spec.choices.end(), value) == spec.choices.end()) {
      std::string list;
      for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      if (!spec.prefix_choice.empty()) list += ", " + spec.prefix_choice + "FILE";
      Fail(key, "\"" + value + "\" is not one of: " + list);
    }
    return value;
  }

  std::vector<double> Polynomial(const Spec& spec) const {
    const std::string& key = spec.info.key;
    const toml::node* node = Node(key);
    if (node == nullptr) Fail(key, "required key is missing (" + spec.info.description + ")");
    std::vector<double> coefficients;
    if (auto array = node->as_array()) {
      coefficients = NumberArray(key, *array);
    } else if (auto table = node->as_table()) {
      for (const auto& [k, v] : *table) {
        if (k.str() != "k0" && k.str() != "normalized") {
          const std::string sub(k.str());
          const std::string full = key + "." + sub;
          const std::string nearer =
              EditDistance(sub, "k0") <= EditDistance(sub, "normalized") ? "k0" : "normalized";
          Fail(full, "unknown key (a polynomial table has k0 and normalized); did you mean " + key +
                         "." + nearer + "?");
        }
      }
      const toml::node* k0 = table->get("k0");
      if (k0 == nullptr) Fail(key + ".k0", "required key is missing (the constant coefficient)");
      double k0_value = 0.0;
      if (auto f = k0->as_floating_point()) {
        k0_value = f->get();
      } else if (auto i = k0->as_integer()) {
        k0_value = static_cast<double>(i->get());
      } else {
        Fail(key + ".k0", FormatValue(*k0) + " is not a number");
      }
      if (!std::isfinite(k0_value)) Fail(key + ".k0", FormatValue(*k0) + " is not finite");
      coefficients.push_back(k0_value);
      if (const toml::node* norm = table->get("normalized")) {
        auto arr = norm->as_array();
        if (!arr) Fail(key + ".normalized", FormatValue(*norm) + " is not an array of numbers");
        for (double c : NumberArray(key + ".normalized", *arr)) coefficients.push_back(k0_value * c);
      }
    } else {
      Fail(key, FormatValue(*node) +
                    " is not a polynomial: give [k0, k1, ...] or { k0 = ..., normalized = [...] }");
    }
    if (coefficients.empty()) Fail(key, "[] has no coefficients: at least k0 is needed");
    if (!(coefficients[0] > 0.0)) {
      Fail(key, fmt::format("k0 = {}: the linear stiffness must be positive", coefficients[0]));
    }
    if (coefficients[0] > spec.range.hi) {
      Fail(key, fmt::format("k0 = {}{} is far outside any physical stiffness (at most {})",
                            coefficients[0], Unit(spec), G(spec.range.hi)));
    }
    for (std::size_t i = 1; i < coefficients.size(); ++i) {
      if (std::abs(coefficients[i]) > 1e15 * coefficients[0])
        Fail(key, fmt::format("coefficient {} = {} is far outside any physical stiffness (|k_i| "
                              "up to 1e15 k0)",
                              i, coefficients[i]));
    }
    return coefficients;
  }

  void CheckRange(const Spec& spec, double value) const {
    const std::string& key = spec.info.key;
    const Range& r = spec.range;
    const std::string note = r.note.empty() ? "" : " (" + r.note + ")";
    if (!std::isfinite(value)) Fail(key, fmt::format("{} is not a finite number", value));
    if (spec.kind == Kind::kInteger) {
      if (value != std::floor(value) || value < r.lo || value > r.hi)
        Fail(key, fmt::format("{} is not a whole number in [{}, {}]", value, G(r.lo), G(r.hi)));
      return;
    }
    if (key == "simulation.alpha0" && !(std::abs(value) < 1.0))
      Fail(key, fmt::format("{} rad is outside the model's range (|alpha| < 1 rad)", value));
    if (r.lo == 0.0 && r.lo_open && !(value > 0.0))
      Fail(key, fmt::format("{} must be positive{}", value, Unit(spec)));
    if (r.lo == 0.0 && !r.lo_open && value < 0.0)
      Fail(key, fmt::format("{} must not be negative{}", value, Unit(spec)));
    if (r.lo_open ? !(value > r.lo) : value < r.lo)
      Fail(key, fmt::format("{} must be {} {}{}{}", value, r.lo_open ? "above" : "at least", G(r.lo),
                            Unit(spec), note));
    if (r.hi_open ? !(value < r.hi) : value > r.hi) {
      // A bound of a quantity (not of a fraction): far outside any physical value.
      const bool physical = r.hi >= 10.0 && !r.hi_open;
      Fail(key, fmt::format("{} must be {} {}{}{}", value, r.hi_open ? "below" : "at most", G(r.hi),
                            Unit(spec), physical ? " (far outside any physical value)" : note));
    }
  }

 private:
  static std::string Unit(const Spec& spec) {
    return spec.info.unit.empty() || spec.info.unit == "-" ? "" : " (" + spec.info.unit + ")";
  }

  std::vector<double> NumberArray(const std::string& key, const toml::array& array) const {
    std::vector<double> out;
    for (std::size_t i = 0; i < array.size(); ++i) {
      const toml::node& n = array[i];
      double v = 0.0;
      if (auto f = n.as_floating_point()) {
        v = f->get();
      } else if (auto k = n.as_integer()) {
        v = static_cast<double>(k->get());
      } else {
        Fail(key, fmt::format("element {} = {} is not a number", i, FormatValue(n)));
      }
      if (!std::isfinite(v)) Fail(key, fmt::format("element {} = {} is not finite", i, v));
      out.push_back(v);
    }
    return out;
  }

  void Walk(const toml::table& table, const std::string& prefix) const {
    for (const auto& [k, v] : table) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      const Spec* spec = FindSpec(key);
      if (spec != nullptr) continue;  // Polynomial tables are checked when read.
      bool is_section = false;
      for (const Spec& s : Specs()) {
        if (s.info.key.rfind(key + ".", 0) == 0) is_section = true;
      }
      if (is_section && v.is_table()) {
        Walk(*v.as_table(), key);
        continue;
      }
      if (is_section) {
        Fail(key, FormatValue(v) + " is not a table: [" + key + "] is a section of keys");
      }
      // An override under an unknown table: name the full key it set.
      std::string full = key;
      for (const auto& [ok, origin] : overridden_) {
        if (ok.rfind(key + ".", 0) == 0) full = ok;
      }
      std::string hint = SuggestKey(full);
      if (hint.empty() && v.is_table()) {
        const std::string section = SuggestSection(key);
        if (!section.empty()) hint = "[" + section + "]";
      }
      Fail(full, "unknown key" + (hint.empty() ? std::string() : "; did you mean " + hint + "?"));
    }
  }

  // The known section nearest to `name` (edit distance <= 2), or empty.
  static std::string SuggestSection(const std::string& name) {
    std::string best;
    int best_distance = 3;
    for (const Spec& s : Specs()) {
      const std::string section = s.info.key.substr(0, s.info.key.find('.'));
      const int d = EditDistance(name, section);
      if (d < best_distance) {
        best_distance = d;
        best = section;
      }
    }
    return best;
  }

  std::string source_;
  toml::table table_;
  std::map<std::string, std::string> overridden_;  // key -> where it was set.
};

// Applies "KEY=VALUE" to the table; returns the key.
std::string ApplyOverride(toml::table& table, const Override& override_) {
  const std::string& assignment = override_.assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set " + assignment, "expected KEY=VALUE, e.g. structure.pitch_damping=0.05");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  toml::table parsed;
  if (const double* number = std::get_if<double>(&override_.value)) {
    parsed.insert("v", *number);  // A flag's typed value, not text.
  } else if (const std::string* word = std::get_if<std::string>(&override_.value)) {
    parsed.insert("v", *word);
  } else {
    try {
      parsed = toml::parse("v = " + value_text);
    } catch (const toml::parse_error&) {
      // A bare word such as quasi-steady: take it as a string.
      parsed = toml::table{};
      parsed.insert("v", value_text);
    }
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  toml::table* node = &table;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* child = node->get(parts[i]);
    if (child == nullptr) {
      node->insert(parts[i], toml::table{});
      child = node->get(parts[i]);
    }
    if (!child->is_table()) {
      std::string prefix;
      for (std::size_t j = 0; j <= i; ++j) prefix += (j ? "." : "") + parts[j];
      throw InputError(override_.origin, prefix + " is not a table; set it whole (" + prefix + "=...)");
    }
    node = child->as_table();
  }
  node->insert_or_assign(parts.back(), *parsed.get("v"));
  return key;
}

// The inertia about the elastic axis: given, or by Eq. 3 from the wing and cam cg inertia.
void ReadInertia(const Parser& p, Case* c) {
  structure::Parameters& s = c->structure;
  const Spec& ea = *FindSpec("structure.inertia_ea");
  const Spec& cg = *FindSpec("structure.inertia_wing_cam_cg");
  const bool has_ea = p.Has(ea.info.key), has_cg = p.Has(cg.info.key);
  if (has_ea && has_cg) {
    p.Fail(cg.info.key,
           "give either inertia_ea or inertia_wing_cam_cg (I_EA then follows from Eq. 3), not both");
  }
  if (!has_ea && !has_cg) {
    p.Fail(ea.info.key,
           "required key is missing (or give inertia_wing_cam_cg and I_EA follows from Eq. 3)");
  }
  if (has_ea) {
    s.inertia_ea = *p.Number(ea);
    return;
  }
  const double b = s.semichord;
  s.inertia_ea = *p.Number(cg) + s.cam_mass * std::pow(s.cam_offset * b, 2) +
                 s.wing_mass * std::pow(s.cg_offset * b, 2);
  c->inertia_from_eq3 = true;
}

// Runs a library Options' Validate, naming the case key of the field it complains about.
template <typename F>
void ValidateAs(const Parser& p, const std::string& prefix, F&& validate) {
  try {
    validate();
  } catch (const InputError& e) {
    p.Fail(prefix + e.where(), e.complaint());
  }
}

// Where the stiffness polynomial k(x) turns non-positive within |x| <= |x0| (the release), or
// nullopt: the restoring force reverses inside the range the motion starts from.
std::optional<double> NonPositiveStiffnessWithin(const std::vector<double>& k, double x0) {
  const double reach = std::abs(x0);
  if (k.size() < 2 || reach == 0.0) return std::nullopt;
  for (int i = 0; i <= 200; ++i) {
    const double x = reach * i / 200.0;
    for (const double y : {x, -x}) {
      double value = 0.0;
      for (std::size_t n = k.size(); n-- > 0;) value = value * y + k[n];
      if (!(value > 0.0)) return y;
    }
  }
  return std::nullopt;
}

// aero.model = rom:FILE: the file resolved, read and checked against the case, before any work.
// Every complaint names where aero.model was set (the file's key, --aero, --set aero.model).
void ReadRomOfCase(const Parser& p, const std::string& source, Case* c) {
  const std::optional<std::string> text = p.String(*FindSpec("aero.model"));
  if (!text || text->rfind(kRomPrefix, 0) != 0) return;
  const std::string where = p.Where("aero.model");
  const std::string file = text->substr(std::string(kRomPrefix).size());
  if (file.empty())
    throw InputError(where, "\"rom:\" needs a model file: rom:FILE (a *.rom.json of lco rom fit)");
  std::filesystem::path path = file;
  // Relative to the case file's folder when the case file says it, else to the working directory.
  if (path.is_relative() && !p.IsOverridden("aero.model"))
    path = (std::filesystem::path(source).parent_path() / path).lexically_normal();
  if (!std::filesystem::exists(path)) throw InputError(where, "no ROM file " + path.string());
  if (std::filesystem::is_directory(path))
    throw InputError(where, path.string() + " is a folder, not a ROM file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, "cannot read the ROM file " + path.string());
  std::stringstream bytes;
  bytes << in.rdbuf();
  aero::RomFile rom;
  try {
    rom = aero::ReadRom(path);
  } catch (const InputError& e) {
    throw InputError(where, e.what());  // "FILE: KEY: what".
  } catch (const nlohmann::json::exception& e) {
    // ReadRom's value() of a key of the wrong type ("kind": 5) escapes its own checks.
    throw InputError(where, path.string() + ": not a lcokit ROM file: " + e.what());
  }
  c->aero.rom_path = path;
  c->aero.rom = std::make_shared<const aero::RomFile>(std::move(rom));
  c->aero.rom_checksum = fmt::format("{:016x}", checkpoint::Checksum(bytes.str()));
  // The section's checks (the elastic axis the moment is about), naming aero.model.
  const aero::RomAeroModel checked(*c->aero.rom, SectionFlowOf(*c), AeroModelLabel(*c), where);
  const double b_rom = c->aero.rom->section.semichord, b = c->structure.semichord;
  if (std::abs(b_rom - b) > 1e-6 * b)
    c->warnings.push_back(fmt::format(
        "{}: the ROM {} was identified on b = {:g} m, the case's semichord is {:g} m: its reduced "
        "model is used at the case's b (another Reynolds number than its training)",
        where, path.string(), b_rom, b));
  // A model its fit did not stand behind is never used silently.
  const nlohmann::json& m = c->aero.rom->metrics;
  if (m.is_object() && m.contains("converged") && m["converged"].is_boolean() && !m["converged"].get<bool>())
    c->warnings.push_back(fmt::format("{}: the fit of the ROM {} did not converge", where, path.string()));
  if (m.is_object() && m.contains("validation") && m["validation"].is_object() &&
      m["validation"].value("passed", true) == false)
    c->warnings.push_back(fmt::format(
        "{}: the ROM {} missed its pass marks on held-out records (NRMSE of CL {:g} %, CM {:g} %; its fit.json)",
        where, path.string(), 100 * m["validation"].value("max_nrmse_cl", 0.0),
        100 * m["validation"].value("max_nrmse_cm", 0.0)));
}

// The rules between keys, and what the library's Options say of their combination.
void Finish(const Parser& p, const std::string& source, Case* c) {
  structure::Parameters& s = c->structure;
  if (s.wing_mass + s.cam_mass > s.total_mass) {
    p.Fail("structure.total_mass",
           fmt::format("{} is less than wing_mass + cam_mass = {}: the plunging mass includes both",
                       s.total_mass, s.wing_mass + s.cam_mass));
  }
  const double s0 = s.static_coupling();
  if (s.total_mass * s.inertia_ea <= s0 * s0) {
    p.Fail(c->inertia_from_eq3 ? "structure.inertia_wing_cam_cg" : "structure.inertia_ea",
           fmt::format("I_EA = {} makes the mass matrix singular (m_t I_EA <= S(0)^2 = {})",
                       s.inertia_ea, s0 * s0));
  }
  const SimulationSettings& sim = c->simulation;
  if (sim.output_rate() * sim.t_end > 5e7) {
    p.Fail(p.IsOverridden("simulation.t_end") && !p.IsOverridden("simulation.output_rate")
               ? "simulation.t_end"
               : "simulation.output_rate",
           fmt::format("{} Hz over {} s is more than 5e7 samples", sim.output_rate(), sim.t_end));
  }
  CfdSettings& cfd = c->cfd;
  const std::string& code = cfd.airfoil.code;
  if (code.size() != 4 ||
      !std::all_of(code.begin(), code.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    p.Fail("cfd.airfoil", "\"" + code + "\" is not a NACA 4-digit code (four digits, e.g. \"0015\", \"2412\")");
  }
  cfd.airfoil = cfd::Naca4::Parse(code, p.Where("cfd.airfoil"));
  const cfd::TimeMeanOptions& u = cfd.unsteady;
  if (u.transient >= u.time) {
    p.Fail(p.Has("cfd.unsteady_transient") ? "cfd.unsteady_transient" : "cfd.unsteady_time",
           fmt::format("unsteady_transient = {} c/U must be shorter than unsteady_time = {} c/U (the rest is averaged)",
                       u.transient, u.time));
  }
  if ((u.time - u.transient) / u.dt < 16.0) {
    p.Fail(p.Has("cfd.unsteady_time_step") ? "cfd.unsteady_time_step" : "cfd.unsteady_time",
           fmt::format("unsteady_time_step = {} c/U leaves fewer than 16 steps in the averaging window "
                       "(unsteady_time {} minus unsteady_transient {} c/U)",
                       u.dt, u.time, u.transient));
  }
  if (u.time / u.dt > 1e7) {
    p.Fail("cfd.unsteady_time_step", fmt::format("{} c/U over unsteady_time = {} c/U is more than 1e7 steps",
                                                 u.dt, u.time));
  }
  // Default: the elastic axis, (1 + a) / 2 chords aft of the leading edge.
  if (!p.Has("cfd.moment_reference")) cfd.moment_reference = 0.5 * (1.0 + s.elastic_axis);
  cfd::GridOptions& grid = cfd.grid;
  if (grid.airfoil_cells >= grid.ni || (grid.ni - grid.airfoil_cells) % 2 != 0 || grid.airfoil_cells % 2 != 0) {
    p.Fail(p.Has("cfd.airfoil_cells") ? "cfd.airfoil_cells" : "cfd.ni",
           fmt::format("airfoil_cells = {} and ni = {}: airfoil_cells must be even and less than ni, "
                       "and ni - airfoil_cells even (the two wake sides)",
                       grid.airfoil_cells, grid.ni));
  }
  grid.chord = 2.0 * s.semichord;
  ValidateAs(p, "cfd.", [&] { grid.Validate(); });
  ValidateAs(p, "", [&] { cfd.solver.Validate(); });
  ValidateAs(p, "", [&] { cfd.unsteady.Validate(); });
  s.Validate();  // The library's own check; the above has said everything it can.
  ReadRomOfCase(p, source, c);
  // Warnings: a stiffness that reverses inside the release.
  for (const auto& [key, k, x0, unit] :
       {std::tuple{"structure.pitch_stiffness", &s.pitch_stiffness, sim.alpha0, "rad"},
        std::tuple{"structure.plunge_stiffness", &s.plunge_stiffness, sim.h0, "m"}}) {
    if (const auto x = NonPositiveStiffnessWithin(*k, x0)) {
      c->warnings.push_back(fmt::format(
          "{}: {} turns non-positive at {:.4g} {}, inside the release ({} = {:g} {}): the spring "
          "pushes away from equilibrium there",
          source, key, *x, unit, std::string(key).find("pitch") != std::string::npos ? "alpha0" : "h0",
          x0, unit));
    }
  }
}

// `digits` 0: the shortest text that reads back exactly.
std::string NumberText(double v, int digits) {
  return digits == 0 ? fmt::format("{}", v) : fmt::format("{:.{}g}", v, digits);
}

std::string ValueAsText(const Value& v, int digits) {
  if (const double* x = std::get_if<double>(&v)) return NumberText(*x, digits);
  if (const std::string* x = std::get_if<std::string>(&v)) return *x;
  std::string s;
  for (double x : std::get<std::vector<double>>(v)) s += (s.empty() ? "" : ", ") + NumberText(x, digits);
  return "[" + s + "]";
}

}  // namespace

const std::vector<KeyInfo>& Schema() {
  static const std::vector<KeyInfo> schema = [] {
    std::vector<KeyInfo> out;
    for (const Spec& s : Specs()) out.push_back(s.info);
    return out;
  }();
  return schema;
}

std::string SchemaMarkdown() {
  std::string out = "| key | unit | required (default) | accepted | meaning |\n|---|---|---|---|---|\n";
  for (const KeyInfo& k : Schema()) {
    const std::string unit = k.unit == "-" ? "" : k.unit;
    const std::string required = k.required ? "yes" : "no (" + k.default_text + ")";
    std::string meaning = k.description;
    if (!k.doc.empty()) meaning += "; " + k.doc;
    auto escape = [](std::string text) {  // A | inside a markdown table cell.
      for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2))
        text.replace(at, 1, "\\|");
      return text;
    };
    out += fmt::format("| `{}` | {} | {} | {} | {} |\n", k.key, unit, required, escape(k.range),
                       escape(meaning));
  }
  return out;
}

std::string SuggestKey(const std::string& key) {
  std::string best;
  int best_distance = 1 << 30;
  for (const Spec& s : Specs()) {
    // Compare whole keys and, within the same section, the last component.
    int d = EditDistance(key, s.info.key);
    const int d_last = EditDistance(Last(key), Last(s.info.key));
    d = std::min(d, d_last + (key.substr(0, key.rfind('.') + 1) ==
                                      s.info.key.substr(0, s.info.key.rfind('.') + 1)
                                  ? 0
                                  : 2));
    if (d < best_distance) {
      best_distance = d;
      best = s.info.key;
    }
  }
  const int limit = std::max(2, static_cast<int>(Last(key).size()) / 3);
  return best_distance <= limit ? best : std::string();
}

Case ParseCase(const std::string& text, const std::string& source,
               const std::vector<Override>& overrides) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}", source, where.line, where.column),
                     std::string(e.description()));
  }
  std::map<std::string, std::string> overridden;
  for (const Override& o : overrides) overridden[ApplyOverride(table, o)] = o.origin;
  Parser p(source, std::move(table), overridden);
  p.CheckUnknownKeys();

  Case c;
  c.source = source;
  c.name = std::filesystem::path(source).stem().string();
  for (const Spec& s : Specs()) {
    switch (s.kind) {
      case Kind::kNumber:
      case Kind::kInteger:
        if (const auto v = p.Number(s)) s.set(c, *v);
        break;
      case Kind::kText:
      case Kind::kChoice:
        if (const auto v = p.String(s)) s.set(c, *v);
        break;
      case Kind::kPolynomial:
        s.set(c, p.Polynomial(s));
        break;
      case Kind::kInertia:
        if (s.info.key == "structure.inertia_ea") ReadInertia(p, &c);
        break;
    }
  }
  Finish(p, source, &c);
  c.origins = overridden;
  return c;
}

Override Override::FromSet(const std::string& assignment) {
  return Override{assignment, "--set " + assignment.substr(0, assignment.find('=')), {}};
}

Override Override::Number(const std::string& key, double value, const std::string& origin) {
  return Override{fmt::format("{}={}", key, value), origin, value};
}

Override Override::Word(const std::string& key, const std::string& value, const std::string& origin) {
  return Override{key + "=" + value, origin, value};
}

Case LoadCase(const std::filesystem::path& path, const std::vector<Override>& overrides) {
  if (std::filesystem::is_directory(path)) {
    throw InputError(path.string(), "is a folder, not a case file");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open the case file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseCase(buffer.str(), path.string(), overrides);
}

std::string WhereOf(const Case& c, const std::string& key) {
  const auto it = c.origins.find(key);
  return it != c.origins.end() ? it->second : c.source + ":" + key;
}

std::vector<std::pair<std::string, std::string>> ResolvedValues(const Case& c) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Spec& s : Specs()) {
    if (!s.get || s.info.key == "case.name" || s.info.key == "case.description") continue;
    out.emplace_back(s.info.key, ValueAsText(s.get(c), 0));
  }
  // A ROM's parameters are in its file, not in the case: its bytes fix the result.
  if (c.aero.uses_rom()) out.emplace_back("aero.model.file_checksum", c.aero.rom_checksum);
  return out;
}

std::string ValueText(const Case& c, const std::string& key) {
  const Spec* s = FindSpec(key);
  return s != nullptr && s->get ? ValueAsText(s->get(c), 8) : std::string();
}

aero::SectionFlow SectionFlowOf(const Case& c) {
  aero::SectionFlow s;
  s.semichord = c.structure.semichord;
  s.elastic_axis = c.structure.elastic_axis;
  s.span = c.structure.span;
  s.density = c.flow.density;
  s.lift_slope = c.aero.lift_slope;
  return s;
}

std::shared_ptr<const aero::AeroModel> MakeAeroModel(const Case& c) {
  if (c.aero.uses_rom())
    return std::make_shared<aero::RomAeroModel>(*c.aero.rom, SectionFlowOf(c), AeroModelLabel(c),
                                                WhereOf(c, "aero.model"));
  return aero::MakeAnalyticModel(c.aero.model, SectionFlowOf(c));
}

std::string AeroModelLabel(const Case& c) {
  return c.aero.uses_rom() ? kRomPrefix + c.aero.rom_path.string() : aero::ToString(c.aero.model);
}

coupling::AeroelasticSystem MakeSystem(const Case& c) {
  return coupling::AeroelasticSystem(MakeStructure(c), MakeAeroModel(c), c.flow.velocity);
}

Eigen::VectorXd ReleaseStateOf(const Case& c, const coupling::AeroelasticSystem& system) {
  return system.ReleaseState(c.simulation.h0, c.simulation.alpha0);
}

structure::NataStructure MakeStructure(const Case& c) {
  return structure::NataStructure(c.structure, c.simulation.structure, c.simulation.damping);
}

march::IntegratorOptions IntegratorOptionsOf(const Case& c) { return c.simulation.integrator; }

checkpoint::Fingerprint CaseFingerprint(const Case& c) {
  checkpoint::Fingerprint f;
  for (const auto& [key, value] : ResolvedValues(c)) f.Add(key, value);
  return f;
}

}  // namespace lcokit::config
