// The library's Options of the flow solver, its grid, the time-accurate runs and the coupling,
// from a case, validated: an InputError names the case key (FILE:cfd.KEY).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "lcokit/cfd/forced_run.h"
#include "lcokit/cfd/grid.h"
#include "lcokit/cfd/naca.h"
#include "lcokit/cfd/solver.h"
#include "lcokit/cfd/time_mean.h"
#include "lcokit/config/case.h"
#include "lcokit/march/coupled_run.h"
#include "lcokit/core/flow_scales.h"
#include "lcokit/coupling/partitioned.h"

namespace lcokit::config {

// U, rho, nu and b of the case.
FlowScales FlowScalesOf(const Case& c);
// The flow solver and the coupled runs need U > 0 (the case allows 0: in vacuo). InputError
// naming where the velocity came from and `what` needs it ("a polar") otherwise.
void RequirePositiveVelocity(const Case& c, const std::string& what);

// The flow solver's settings (keys under cfd.).
struct CfdSetup {
  cfd::GridOptions grid;  // Chord in m (2 b).
  cfd::SolverOptions solver;
  cfd::Naca4 section;
  double reynolds = 0.0;  // flow.velocity * chord / flow.kinematic_viscosity.
};
CfdSetup MakeCfdSetup(const Case& c);

// The grid of the setup (in m); a folded grid is an InputError naming FILE:cfd (`where`
// overrides it, e.g. "--wall-spacing" for lco cfd grid), before any output is written.
cfd::StructuredGrid GenerateCheckedGrid(const Case& c, const cfd::Naca4& section,
                                        const cfd::GridOptions& options,
                                        cfd::GridSummary* summary, const std::string& where = "");
// The same scaled to chord units (the flow solver's lengths), for the time-accurate runs.
cfd::StructuredGrid GenerateChordGrid(const Case& c, const CfdSetup& setup);

// The time-accurate fallback of a polar (cfd.unsteady_*, cfd.max_inner, cfd.inner_drop).
cfd::TimeMeanOptions TimeMeanOptionsOf(const Case& c);
// Dual time stepping of forced and coupled runs with the physical step dt (s).
cfd::DualTimeOptions DualTimeOptionsOf(const Case& c, double dt_seconds);
// A forced-motion run of the case's flow solver (cfd.*) in `motion`: steps of dt (s), the moment
// and the pitch axis at the elastic axis (cfd.moment_reference), checkpoints every
// cfd.checkpoint_every steps (the caller sets the file, fingerprint and callbacks).
cfd::ForcedRunOptions ForcedRunOptionsOf(const Case& c, std::shared_ptr<const cfd::PrescribedMotion> motion,
                                         double dt_seconds, int steps);

// The coupling's options (coupling.*) with the physical step dt (s).
coupling::CouplingOptions CouplingOptionsOf(const Case& c, double dt_seconds);


// The physical step of a coupled run (s): coupling.time_step, or coupling.steps_per_cycle per
// period of the highest in-vacuo mode.
double CoupledTimeStepOf(const Case& c);
// A coupled run of the case as lco couple makes it: that step, the steps over simulation.t_end,
// the coupling options and the release (h0, alpha0 at rest). InputError naming
// FILE:coupling.time_step if the step count is outside [1, 1e7]. The caller adds the checkpoint,
// fingerprint and callbacks.
march::CoupledRunOptions CoupledRunOptionsOf(const Case& c);
// The override a coupled run's flow model makes: aero.model for quasi-steady, theodorsen and
// rom:FILE, cfd.model for sa, sst, ke, laminar and euler; InputError at `origin` otherwise.
Override CoupledModelOverride(const std::string& model, const std::string& origin);

// What lco couple calls its flow module ("RANS sa", "Euler", ...).
std::string CfdFlowLabel(const std::string& model);
bool IsAnalyticFlowModel(const std::string& model);  // quasi-steady | theodorsen | rom:FILE.

// The flow module of a coupled run with the physical step dt (s): the model of the case
// (aero.model) when `model` is quasi-steady, theodorsen or rom:FILE, else the embedded flow solver
// (cfd.model) on the case's grid in chords, started from the steady flow around the held section.
struct CoupledFlow {
  std::unique_ptr<coupling::FlowModule> module;
  // "RANS sa on NACA 0015 300x40, Re 2.554e+05", "theodorsen (analytic)", "rom:F (identified ROM)".
  std::string description;
};
// `steady_progress` follows the steady solve at the release (may be empty). A release beyond the
// grid's motion range (|alpha0| >= cfd::kMaxGridPitch) is an InputError for the flow solver.
CoupledFlow MakeCoupledFlow(const Case& c, const std::string& model, double dt_seconds,
                            std::function<void(const cfd::IterationRecord&)> steady_progress = nullptr);

}  // namespace lcokit::config
