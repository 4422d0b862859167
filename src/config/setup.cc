#include "lcokit/config/setup.h"

#include <fmt/format.h>

#include <algorithm>

#include "lcokit/core/error.h"
#include "lcokit/cfd/prescribed_motion.h"
#include "lcokit/coupling/cfd_flow_module.h"

namespace lcokit::config {
namespace {

// Runs `validate`, renaming the field of an InputError to the case key `prefix` + field.
template <typename F>
void ValidateAs(const Case& c, const std::string& prefix, F&& validate) {
  try {
    validate();
  } catch (const InputError& e) {
    throw InputError(c.source + ":" + prefix + e.where(), e.complaint());
  }
}


}  // namespace

FlowScales FlowScalesOf(const Case& c) {
  return {c.flow.velocity, c.flow.density, c.flow.kinematic_viscosity, c.structure.semichord};
}

void RequirePositiveVelocity(const Case& c, const std::string& what) {
  if (!(c.flow.velocity > 0.0))
    throw InputError(WhereOf(c, "flow.velocity"),
                     fmt::format("{} m/s: {} needs a positive velocity", c.flow.velocity, what));
}

CfdSetup MakeCfdSetup(const Case& c) {
  CfdSetup s;
  s.grid = c.cfd.grid;  // Validated with the case (its chord is 2 b).
  s.solver = c.cfd.solver;
  s.section = c.cfd.airfoil;
  s.reynolds = FlowScalesOf(c).reynolds();
  return s;
}

cfd::StructuredGrid GenerateCheckedGrid(const Case& c, const cfd::Naca4& section,
                                        const cfd::GridOptions& go, cfd::GridSummary* summary,
                                        const std::string& where) {
  cfd::StructuredGrid grid = cfd::GenerateCGrid(section, go, summary);
  if (!(summary->smoothed.min_area > 0.0)) {
    // Folded before any smoothing: the section itself (an outline that crosses itself) or the
    // algebraic spacing; folded only after it: the smoothing, which the repair could not undo.
    const bool algebraic = !(summary->algebraic.min_area > 0.0);
    throw InputError(
        where.empty() ? c.source + ":cfd" : where,
        fmt::format("the {}x{} grid around NACA {} with wall_spacing {:g} and {} airfoil cells "
                    "folds (smallest cell area {:.3g} m^2, {}): {}",
                    go.ni, go.nj, section.code, go.wall_spacing, go.airfoil_cells,
                    summary->smoothed.min_area,
                    algebraic ? "already before smoothing" : "after smoothing and its repair",
                    algebraic ? "check cfd.airfoil (a thick, highly cambered section can cross "
                                "itself) and the spacing options"
                              : "choose a smaller wall_spacing or more nj"));
  }
  return grid;
}

cfd::StructuredGrid GenerateChordGrid(const Case& c, const CfdSetup& setup) {
  cfd::GridSummary summary;
  cfd::StructuredGrid grid = GenerateCheckedGrid(c, setup.section, setup.grid, &summary);
  const double chord = setup.grid.chord;
  for (int j = 0; j <= grid.nj(); ++j)
    for (int i = 0; i <= grid.ni(); ++i) {
      grid.x(i, j) /= chord;
      grid.y(i, j) /= chord;
    }
  return grid;
}

cfd::TimeMeanOptions TimeMeanOptionsOf(const Case& c) {
  return c.cfd.unsteady;  // Validated with the case.
}

cfd::DualTimeOptions DualTimeOptionsOf(const Case& c, double dt_seconds) {
  cfd::DualTimeOptions d = c.cfd.dual;
  d.dt = FlowScalesOf(c).ToConvective(dt_seconds);
  ValidateAs(c, "", [&] { d.Validate(); });
  return d;
}

cfd::ForcedRunOptions ForcedRunOptionsOf(const Case& c, std::shared_ptr<const cfd::PrescribedMotion> motion,
                                         double dt, int steps) {
  const CfdSetup setup = MakeCfdSetup(c);
  cfd::ForcedRunOptions o;
  o.motion = std::move(motion);
  o.dt = dt;
  o.steps = steps;
  o.scales = FlowScalesOf(c);
  o.span = c.structure.span;
  o.conditions.reynolds = setup.reynolds;
  o.conditions.moment_reference = {c.cfd.moment_reference, 0.0};  // The pivot: the elastic axis.
  o.solver = setup.solver;
  o.dual = DualTimeOptionsOf(c, dt);
  o.checkpoint_every = c.cfd.checkpoint_every;
  return o;
}

coupling::CouplingOptions CouplingOptionsOf(const Case& c, double dt_seconds) {
  coupling::CouplingOptions co = c.coupling.options;
  co.dt = dt_seconds;
  co.chord = FlowScalesOf(c).chord();
  co.velocity = c.flow.velocity;
  ValidateAs(c, "", [&] { co.Validate(); });
  return co;
}


std::string CfdFlowLabel(const std::string& model) {
  if (model == "euler") return "Euler";
  if (model == "laminar") return "laminar Navier-Stokes";
  return "RANS " + model;
}

double CoupledTimeStepOf(const Case& c) {
  if (c.coupling.time_step > 0.0) return c.coupling.time_step;
  const double f_max = MakeStructure(c).InVacuoModes().frequency_hz.maxCoeff();
  return 1.0 / (c.coupling.steps_per_cycle * f_max);
}

march::CoupledRunOptions CoupledRunOptionsOf(const Case& c) {
  const double dt = CoupledTimeStepOf(c);
  march::CoupledRunOptions o;
  const double steps = std::round(c.simulation.t_end / dt);
  if (!(steps >= 1 && steps <= 1e7))
    throw InputError(c.source + ":coupling.time_step",
                     fmt::format("{} steps of {:g} s over {:g} s (at most 1e7)", steps, dt, c.simulation.t_end));
  o.steps = static_cast<int>(steps);
  o.coupling = CouplingOptionsOf(c, dt);
  o.y0 = Eigen::Vector4d(c.simulation.h0, c.simulation.alpha0, 0.0, 0.0);
  o.checkpoint_every = c.coupling.checkpoint_every;
  return o;
}

Override CoupledModelOverride(const std::string& model, const std::string& origin) {
  if (IsAnalyticFlowModel(model)) return Override::Word("aero.model", model, origin);
  if (model != "euler" && model != "laminar" && model != "sa" && model != "sst" && model != "ke")
    throw InputError(origin, fmt::format("\"{}\" is not one of sa, sst, ke, laminar, euler, quasi-steady, "
                                         "theodorsen, rom:FILE", model));
  return Override::Word("cfd.model", model, origin);
}

bool IsAnalyticFlowModel(const std::string& model) {
  return model == "quasi-steady" || model == "theodorsen" || model.rfind("rom:", 0) == 0;
}

CoupledFlow MakeCoupledFlow(const Case& c, const std::string& model, double dt,
                            std::function<void(const cfd::IterationRecord&)> steady_progress) {
  CoupledFlow out;
  const FlowScales scales = FlowScalesOf(c);
  if (IsAnalyticFlowModel(model)) {
    out.module = coupling::MakeAnalyticFlowModule(MakeAeroModel(c), c.flow.velocity);
    out.description = AeroModelLabel(c) + (c.aero.uses_rom() ? " (identified ROM)" : " (analytic)");
    return out;
  }
  if (!(std::abs(c.simulation.alpha0) < cfd::kMaxGridPitch))
    throw InputError(WhereOf(c, "simulation.alpha0"),
                     fmt::format("{} rad is beyond the moving grid's range (|alpha| < {} rad): the "
                                 "flow solver cannot follow that release",
                                 c.simulation.alpha0, cfd::kMaxGridPitch));
  const CfdSetup setup = MakeCfdSetup(c);
  coupling::CfdFlowSetup cs{.grid = GenerateChordGrid(c, setup),
                            .pivot = Eigen::Vector2d(c.cfd.moment_reference, 0.0),
                            .conditions = {},
                            .solver = setup.solver,
                            .dual = DualTimeOptionsOf(c, dt),
                            .scales = scales,
                            .span = c.structure.span,
                            .steady_progress = std::move(steady_progress)};
  cs.conditions.reynolds = setup.reynolds;
  cs.conditions.moment_reference = cs.pivot;
  cs.solver.point_vortex = false;  // In unsteady flow the far field sees the shed wake too.
  out.description = fmt::format("{} on NACA {} {}x{}, Re {:.4g}", CfdFlowLabel(model),
                                setup.section.code, setup.grid.ni, setup.grid.nj, setup.reynolds);
  out.module = coupling::MakeCfdFlowModule(std::move(cs));
  return out;
}

}  // namespace lcokit::config
