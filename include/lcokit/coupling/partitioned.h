// Partitioned, strongly coupled aeroelastic time marching: the role the seed's MDICE plays. A
// structural module and a flow module, each behind a small interface, advance together every
// physical time step; within each step the sub-iterations
//
//   interface motion m_k --flow--> loads F_k --structure--> motion s_k,   r_k = s_k - m_k,
//   m_{k+1} = m_k + omega_k r_k   (Aitken's dynamic relaxation)
//
// run until the interface residual |r_k| (scaled, below) is under the tolerance: the motion the
// flow saw is the motion its loads produce. The first motion of a step comes from the structure
// driven by the second-order load predictor F = 2 F^n - F^{n-1}.
//
// Both sides use the backward-differentiation formula of the flow's dual time stepping: BDF1 on
// the first step, BDF2 after, so a converged step is the monolithic BDF2 step of the whole
// system (second order in dt). With an analytic flow module the coupled march therefore
// converges to `lco simulate`'s solution as dt^2 (tests/coupling/partitioned_test.cc).
//
// Units are physical (m, rad, s, N, N m); motions as aero::Motion (h down, alpha nose up about
// the elastic axis), loads as the structure sees them (lift up, moment nose up about the elastic
// axis, whole span, added mass included).
#pragma once

#include <Eigen/Dense>
#include <istream>
#include <memory>
#include <ostream>
#include <string>

#include "lcokit/aero/aero_model.h"
#include "lcokit/structure/nata_structure.h"

namespace lcokit::coupling {

// The section's rigid motion at one instant with its accelerations.
struct InterfaceMotion {
  double h = 0.0, alpha = 0.0;          // m, rad.
  double hdot = 0.0, alphadot = 0.0;    // m/s, rad/s.
  double hddot = 0.0, alphaddot = 0.0;  // m/s^2, rad/s^2.
};

struct InterfaceLoads {
  double lift = 0.0;    // N, positive up.
  double moment = 0.0;  // N m about the elastic axis, positive nose up.
};

// What one flow solve of an open step reports.
struct FlowSolveRecord {
  InterfaceLoads loads;
  double cl = 0.0, cd = 0.0, cm = 0.0;  // Coefficients (per unit dynamic pressure, chord, span).
  int inner_iterations = 0;             // Flow-solver iterations (0 for analytic modules).
  bool inner_converged = true;
  bool diverged = false;
  std::string message;       // For a divergence: where.
  double grid_seconds = 0.0;  // Wall time moving the grid, s.
  double flow_seconds = 0.0;  // Wall time in the flow iterations, s.
};

// A flow module: the loads on the section for its motion, advanced one physical step at a time.
class FlowModule {
 public:
  virtual ~FlowModule() = default;
  virtual std::string name() const = 0;
  // The flow settled around the section held at `start` (the wind-tunnel release), then
  // time-accurate stepping with the physical step dt (s). Returns the loads there; a flow that
  // cannot be settled returns diverged = true.
  virtual FlowSolveRecord Initialise(const InterfaceMotion& start, double dt) = 0;
  // Instead of Initialise: the state of a checkpoint taken at a step boundary (Save).
  virtual void Resume(const InterfaceMotion& start, double dt, std::istream& is,
                      const std::string& where) = 0;
  // Opens the step n -> n + 1 with the first motion (at t_{n+1}) the sub-iterations try.
  virtual void BeginStep(const InterfaceMotion& motion) = 0;
  // The open step's flow for the section's motion `motion` at t_{n+1} (the last one wins).
  virtual FlowSolveRecord Solve(const InterfaceMotion& motion) = 0;
  // The open step's last Solve becomes level n + 1.
  virtual void EndStep() = 0;
  virtual void Save(std::ostream& os) const = 0;
  // d[L; M]/d[h''; alpha''] the module resolves explicitly (for the initial accelerations).
  virtual Eigen::Matrix2d AddedMass() const { return Eigen::Matrix2d::Zero(); }
};

// An analytic aerodynamic model (aero::AeroModel, e.g. quasi-steady or Jones-Wagner Theodorsen)
// as a flow module: its internal states advanced by the same BDF, its added-mass loads from the
// interface accelerations.
std::unique_ptr<FlowModule> MakeAnalyticFlowModule(std::shared_ptr<const aero::AeroModel> model,
                                                   double velocity);

// The structure: M(alpha) q'' = f(q, q') + [-L; M], state y = (h, alpha, h', alpha').
class StructureStepper {
 public:
  explicit StructureStepper(structure::NataStructure structure);

  // Time 0 at rest or moving with y0, the loads there `loads0`, an added mass A of the flow
  // module (for the initial accelerations: (M - B A) q'' = f + B [L0; M0], B = diag(-1, 1)).
  void Start(const Eigen::Vector4d& y0, const InterfaceLoads& loads0,
             const Eigen::Matrix2d& added_mass);

  struct Solution {
    Eigen::Vector4d y;     // At t_{n+1}.
    Eigen::Vector2d qddot;  // The BDF derivative of the rates: the accelerations.
    int newton_iterations = 0;
    bool converged = false;
    InterfaceMotion motion() const;
  };
  // The state at t_{n+1} = t_n + dt under the loads at t_{n+1} (BDF1 at the first step, BDF2
  // after; Newton on the 4 x 4 system with the closed-form structural Jacobian). Const: the
  // coupling calls it once per sub-iteration.
  Solution Solve(const InterfaceLoads& loads, double dt) const;
  // Makes `solution` level n + 1.
  void Accept(const Solution& solution, const InterfaceLoads& loads);

  int step() const { return step_; }
  const Eigen::Vector4d& state() const { return y_n_; }
  const Eigen::Vector2d& acceleration() const { return a_n_; }
  const InterfaceLoads& loads() const { return f_n_; }
  const InterfaceLoads& previous_loads() const { return f_nm1_; }
  const structure::NataStructure& structure() const { return structure_; }
  InterfaceMotion motion() const;

  void Save(std::ostream& os) const;
  void Load(std::istream& is, const std::string& where);

 private:
  structure::NataStructure structure_;
  int step_ = 0;
  Eigen::Vector4d y_n_ = Eigen::Vector4d::Zero(), y_nm1_ = Eigen::Vector4d::Zero();
  Eigen::Vector2d a_n_ = Eigen::Vector2d::Zero();
  InterfaceLoads f_n_, f_nm1_;
};

struct CouplingOptions {
  double dt = 0.0;                 // Physical time step, s.
  double tolerance = 1e-6;         // Interface residual at which a step is accepted.
  int max_subiterations = 20;      // Per step; a step that reaches it is logged unconverged.
  double initial_relaxation = 1.0;  // omega_0 of every step (Aitken after).
  bool aitken = true;               // False: the fixed point relaxed by omega_0 throughout.
  // Scales of the residual: |r| = max(|dh| / c, |dalpha|, |dh'| / U, |dalpha'| c / U,
  // |dh''| c / U^2, |dalpha''| c^2 / U^2) (chord lengths and radians over the flow's time c / U).
  double chord = 1.0, velocity = 1.0;
  void Validate() const;  // InputError naming "coupling.<field>".
};

struct CoupledStepRecord {
  int step = 0;
  double time = 0.0;      // s, at the end of the step.
  int subiterations = 0;  // Flow solves in the step.
  double residual = 0.0;  // Interface residual of the accepted sub-iteration.
  double first_residual = 0.0;  // Of the predictor's motion.
  bool converged = false;       // residual <= tolerance.
  int inner_iterations = 0;     // Flow-solver iterations over the step's sub-iterations.
  bool inner_converged = true;  // Every sub-iteration's inner iterations converged.
  bool diverged = false;
  std::string message;
  FlowSolveRecord flow;  // The accepted flow solve.
  StructureStepper::Solution structure;
  double flow_seconds = 0.0, grid_seconds = 0.0, structure_seconds = 0.0;
};

class PartitionedCoupling {
 public:
  PartitionedCoupling(StructureStepper structure, std::unique_ptr<FlowModule> flow,
                      CouplingOptions options);

  // Releases the section at y0 = (h, alpha, h', alpha') into the settled flow at time 0.
  FlowSolveRecord Initialise(const Eigen::Vector4d& y0);
  // One physical step, strongly coupled.
  CoupledStepRecord Advance();
  // One physical step on a prescribed motion `m` at t_{n+1}: the flow follows it (one solve, no
  // sub-iterations), and the structure is set to it (its levels then hold the prescribed states
  // and the flow's loads, so that Advance continues from there: the release from a known cycle
  // of a spot check, after the flow has been brought onto it).
  CoupledStepRecord AdvancePrescribed(const InterfaceMotion& m);

  double time() const { return options_.dt * structure_.step(); }
  int step() const { return structure_.step(); }
  const StructureStepper& structure() const { return structure_; }
  const FlowModule& flow() const { return *flow_; }
  const CouplingOptions& options() const { return options_; }

  // Checkpoints at a step boundary: the structure's levels and the flow module's state. Resume
  // needs the same start y0 and options; it continues bit for bit.
  void Save(std::ostream& os) const;
  void Resume(const Eigen::Vector4d& y0, std::istream& is, const std::string& where);

 private:
  StructureStepper structure_;
  std::unique_ptr<FlowModule> flow_;
  CouplingOptions options_;
};

}  // namespace lcokit::coupling
