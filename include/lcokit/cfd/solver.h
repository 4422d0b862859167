// Steady incompressible RANS on a structured C-grid: cell-centred finite volume, artificial
// compressibility, second-order upwind Roe flux-difference splitting (flux.h), viscous fluxes with
// the diamond face gradient, and implicit pseudo-time iterations with local time steps solved by
// symmetric line Gauss-Seidel (block-tridiagonal solves along the wall-normal j-lines).
//
// Nondimensional throughout (flux.h): lengths / chord, velocities / U_inf, pressure
// (p - p_inf) / (rho U_inf^2), nu = 1 / Re. The free stream is (cos alpha, sin alpha); the grid is
// not rotated.
//
// Discretisation.
//  - Unknowns W = (p, u, v) per cell, stored with two ghost layers around the (ni x nj) cells.
//  - Inviscid faces: MUSCL kappa-scheme states along the grid line through the face (flux.h), Roe
//    flux. Viscous faces: full stress, gradient on the diamond of the two cell centres and the
//    face's two nodes; node values by the pseudo-Laplacian weights of Holmes & Connell (AIAA
//    89-1932-CP, 1989), clipped to [0, 2], which reproduce linear fields on a smooth grid.
//  - Wake cut: ghost cells of the j = 0 row in the wake are the cells across the cut (cell (i, -1)
//    is (ni - 1 - i, 0), (i, -2) is (ni - 1 - i, 1)), so the cut is an interior face to second
//    order; each side computes the flux with its own orientation, equal and opposite.
//  - Wall (airfoil part of j = 0): the face flux directly, continuity beta U_wall, momentum
//    p_0 n (pressure of the first cell, zero normal gradient) minus the wall shear from the
//    half-diamond between the face midpoint (the wall velocity) and the first cell centre.
//    Euler: slip wall, same pressure flux, no shear. MUSCL ghosts: reflected (no-slip: velocity
//    2 u_wall - u; slip: the normal component reflected).
//  - Far field (j = nj and the outflow lines i = 0, i = ni): Roe flux against ghost cells holding
//    the free stream corrected by the point vortex of the current lift (Thomas & Salas, AIAA J.
//    24(7), 1986, incompressible form): u = U_inf + Gamma / (2 pi r^2) (dy, -dx) about the quarter
//    chord, Gamma = CL / 2 (clockwise for positive lift), p from Bernoulli. Upwinding makes this a
//    characteristic boundary: incoming waves take the far-field values, outgoing the interior.
//
// Pseudo-time iteration (pseudo-time tau, local step dtau = CFL V / rho, rho = half the sum over
// the four faces of (|Theta_p| + c + 2 nu_eff |S| / V) |S|):
//   (V / dtau I + dR/dW) dW = -R(W),
// with dR/dW the first-order operator (frozen-|A| Roe Jacobians of the reconstructed states and
// the two-point part of the viscous Jacobian), solved approximately by `linear_sweeps` symmetric
// sweeps of line Gauss-Seidel: along each j-line a block-tridiagonal (3 x 3) Thomas solve, the i
// neighbours and the cell across the wake cut taken from their latest values. Both cores: the
// C is split into two halves that sweep at the same time and see each other's latest values only
// between sweeps (deterministic for any thread count). CFL grows geometrically from cfl_start to
// cfl_max, and is cut back when the residual grows.
//
// Designed for the moving-grid part: every face carries a normal grid speed vg (zero here) and the
// wall a velocity, the residual and the implicit operator are assembled separately, and
// AddTimeTerms hooks (to come) add the dual-time source.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <istream>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "lcokit/cfd/flux.h"
#include "lcokit/cfd/grid.h"
#include "lcokit/cfd/motion.h"
#include "lcokit/cfd/turbulence.h"

namespace lcokit::cfd {

struct FlowConditions {
  double alpha_deg = 0.0;  // Angle of attack (free stream direction), degrees.
  double reynolds = 1e6;   // U_inf c / nu (ignored for Euler).
  // Moment reference point, chords from the leading edge (NATA: the elastic axis).
  Eigen::Vector2d moment_reference = {0.25, 0.0};
};

// How the steady iterations' CFL ceiling answers a stalled residual (CflCeiling below).
enum class StallControl {
  kAuto,        // By model, from what each needs (measured; CflCeiling's comment): kOff for Euler,
                // kEveryStall for k-eps, kJudged for laminar, SA and SST.
  kJudged,      // An oscillating stall halves the ceiling; a cut that does not ease it is undone.
  kEveryStall,  // Every stall halves the ceiling, down to cfl_start; nothing is undone.
  kOff,         // The ceiling stays at cfl_max (the back-off on a residual jump still acts).
};
// "auto", "judged", "every-stall", "off"; anything else throws InputError(where, ...).
StallControl ParseStallControl(const std::string& name,
                               const std::string& where = "stall_control");
std::string ToString(StallControl control);  // The names ParseStallControl accepts.
// kAuto made concrete for `model`; any other value is returned as it is.
StallControl ResolveStallControl(StallControl control, TurbulenceModel model);

struct SolverOptions {
  TurbulenceModel model = TurbulenceModel::kSpalartAllmaras;
  // Artificial-compressibility parameter (nondimensional, beta / U_inf^2). The converged
  // steady state does not depend on it except through the Roe dissipation's scaling.
  double beta = 5.0;
  // Reconstruction of the mean flow: the unlimited kappa = 1/3 scheme by default. The flows here
  // are smooth (no shocks), and every limiter adds dissipation: on NACA 0012 at Re 6e6, 10 deg,
  // SA, 320 x 64 cells, unlimited CL 1.0648 / CD 0.0132 against the smooth van Albada's 1.0495 /
  // 0.0169 (TMR: 1.09 / 0.0123), with the same iteration count. Limiters stay available.
  MusclOptions muscl{1.0 / 3.0, Limiter::kNone, 1e-6};
  bool second_order_turbulence = false;  // Turbulence convection: first-order upwind (usual).
  double cfl_start = 5.0;                // Pseudo-time CFL at iteration 1.
  double cfl_max = 200.0;                // Reached geometrically by cfl_ramp_iterations.
  int cfl_ramp_iterations = 100;
  StallControl stall_control = StallControl::kAuto;
  double turbulence_cfl_factor = 1.0;  // CFL of the turbulence equations relative to the mean flow.
  int linear_sweeps = 2;               // Symmetric line Gauss-Seidel sweeps per iteration.
  int max_iterations = 3000;
  // Converged when the RMS residual of every mean-flow equation has fallen by `residual_drop`
  // from its largest value in the first iterations (or the reference of the solver warm-started
  // from, if larger: FlowSolver::CopyStateFrom) AND CL, CD, CM have changed by less than
  // `load_tolerance` over the last `load_window` iterations.
  double residual_drop = 1e-6;
  double load_tolerance = 1e-5;
  int load_window = 50;
  // Divergence: any NaN/Inf, or the RMS residual above `divergence_factor` times its first value
  // (1e6 let a blown-up run, CL 72 and residual 3e9, iterate 600 more times;
  // studies/cfd-validation).
  double divergence_factor = 1e4;
  // OpenMP threads (1 or 2 halves of the C); grids under 5000 cells always use one.
  int threads = 2;
  bool point_vortex = true;  // Far-field circulation correction (off: plain free stream).

  // Throws InputError naming the first bad field (as "cfd.<field>").
  void Validate() const;
};

// Aerodynamic coefficients (per unit span, on rho U_inf^2 c / 2), lift normal and drag parallel
// to the free stream, moment positive nose-up about FlowConditions::moment_reference.
struct Loads {
  double cl = 0.0, cd = 0.0, cm = 0.0;
  double cd_pressure = 0.0, cd_friction = 0.0;
  double cx = 0.0, cy = 0.0;  // Body axes (x along the chord).
};

// Wall distributions at the airfoil faces, from the lower trailing edge round the nose to the
// upper trailing edge.
struct WallDistribution {
  std::vector<double> x, y;    // Face midpoints, chords.
  std::vector<double> cp;      // 2 p (p_inf = 0).
  std::vector<double> cf;      // 2 tau_w . t, t the unit tangent in the +i direction of the C
                               // reversed on the lower side, i.e. positive for flow towards +x.
  std::vector<double> y_plus;  // First-cell-centre y+ from the local friction velocity.
  std::vector<bool> upper;     // Upper surface.
};

struct IterationRecord {
  int iteration = 0;
  double cfl = 0.0;
  std::array<double, 3> residual{};  // RMS of R / V: continuity, x- and y-momentum.
  std::array<double, 2> turbulence_residual{};
  double cl = 0.0, cd = 0.0, cm = 0.0;
};

// Stall control of the steady iterations: after the CFL ramp, every `window` iterations, the
// CFL ceiling (a factor on SolverOptions::cfl_max, 1 at the start) is halved when the window's
// smallest residual is not below 0.7 of the previous window's AND the residual rose in at least
// a tenth of the window's iterations: an oscillating stall, what too high a CFL does on fine
// near-wall grids (NACA 0012, Re 6e6, 272 x 68 at CFL 200: residual stuck at 4e-3 with CL
// swinging 0.96-1.10; one halving converges it in 863 iterations). A cut is judged by the
// window after it: if that window is still stalled and its ratio no better than the one that
// caused the cut (by 0.05), the cut is undone and no further cut is made.
// Until 2026-12-14 every stall was cut and no cut was undone: a residual that falls slowly but
// steadily (a warm-started polar point, the angle change decaying; the same grid, 10 deg from
// 0 deg at CFL 50) was halved four times to CFL 5 and stopped at a residual drop of 0.58 after
// 3000 iterations where the cold start converges; a residual at its floor (SST, same grid,
// drop 2e-6) was cut four times and rose tenfold at the lower CFL (studies/cfd-validation).
// k-eps keeps the rule before 2026-12-14 (kEveryStall: every stall halved, no undo): its steady
// iterations need the cascade down to CFL 5 (seed grid, 6 deg: converged in 2987 iterations at
// CFL 5; with the new rule the first halving was undone and the point oscillated at CFL 200
// with CL 0.69 instead of 0.615, and at 12-16 deg the steady iterates became meaningless: CD
// 0.13-0.48). Euler has no stall control (StallControl::kAuto): on the seed grid it never
// acts (every Euler point of the -4..20 deg polar converges or diverges before its first
// window ends), and on finer grids (450 x 60, 600 x 80) it defeated every cold start. The
// impulsive start leaves separated fluid that only convection removes, for 1200-4400
// iterations at CFL 50. The control read that as a stall and cut the CFL to 5-12.5, where the
// wash-out takes 4-10 times longer. 600 x 80 at 8 deg: not converged in 5000 iterations with
// the control, converged in 3622 without it. A controller that also raises the ceiling again
// when the residual is calm might serve every model with one rule; not done.
class CflCeiling {
 public:
  static constexpr int kWindow = 100;
  // `start`: the first iteration watched (after the ramp); `min_factor`: the ceiling's floor;
  // `rule`: kJudged, kEveryStall or kOff (the ceiling never moves), not kAuto
  // (ResolveStallControl first).
  CflCeiling(int start, double min_factor, StallControl rule = StallControl::kJudged);
  // Feeds iteration `it`'s residual (the sum of the mean-flow RMS residuals); true when the
  // ceiling has just been halved.
  bool Update(int it, double total);
  double factor() const { return factor_; }
  int cuts() const { return cuts_; }      // Halvings made (an undone one included).
  int undone() const { return undone_; }  // Halvings undone (0 or 1).

 private:
  int start_;
  double min_factor_;
  StallControl rule_;
  double factor_ = 1.0;
  int cuts_ = 0, undone_ = 0, rises_ = 0;
  bool pending_ = false;        // A cut at the end of the last window, to be judged.
  double ratio_at_cut_ = 0.0;  // The stall ratio that caused it.
  double previous_ = std::numeric_limits<double>::infinity();
  double window_min_ = std::numeric_limits<double>::infinity();
  double previous_window_min_ = std::numeric_limits<double>::infinity();
};

struct SteadySummary {
  enum class Status { kConverged, kNoConvergence, kDiverged };
  Status status = Status::kNoConvergence;
  std::string message;  // One line: what happened, where (iteration, cell) for a divergence.
  int iterations = 0;
  double residual_drop = 0.0;  // Max over equations of final / reference RMS residual.
  Loads loads;
  double seconds = 0.0;
  std::vector<IterationRecord> history;
};
std::string ToString(SteadySummary::Status status);

// Time-accurate mode: dual time stepping, second-order backward (BDF2) in physical time (the
// first step after StartUnsteady first-order), the pseudo-time iterations inside each step.
struct DualTimeOptions {
  double dt = 0.0;     // Physical time step, c / U_inf (> 0).
  int max_inner = 50;  // Pseudo-time iterations per physical step, at most.
  int min_inner = 2;
  // Inner convergence: every mean-flow RMS residual (with the physical time term) below this
  // fraction of its value at the step's first inner iteration. 1e-1 with the extrapolated start:
  // within 0.15 % in gain and 0.06 deg in phase of 1e-3 (pitch, k = 0.1, Euler; SA on the seed
  // grid within 0.01 %), at 4-10 inner iterations instead of 8-22 for 1e-2
  // (studies/cfd-validation/unsteady).
  double inner_drop = 1e-1;
  // Absolute floor (off at 0): a step is also converged when every mean-flow RMS residual is
  // below inner_floor times what the steady solver calls converged, SolverOptions::residual_drop
  // times the steady reference residual of the last SolveSteady (the largest of its first 5
  // iterations, per equation; kept in checkpoints; no floor without a SolveSteady). With 1 a flow
  // steady in time, whose first inner residual is already at that level, ends its steps at
  // min_inner instead of spending up to max_inner on a tenfold drop of it. Off by default: the
  // unsteady residuals of ordinary steps reach that level too (seed-grid SA forced pitch: one
  // step of 200 ended an iteration earlier, CL changed by 1.5e-5 relative), so it changes results.
  double inner_floor = 0.0;
  // Line Gauss-Seidel sweeps per inner iteration (at least the steady options'): 4 converge the
  // inner iterations twice as fast per iteration as 2 for 1.4 times the cost (SA, seed grid).
  int linear_sweeps = 4;
  // Start each step's inner iterations from 2 W^n - W^{n-1} (mean flow) instead of W^n, if the
  // step before converged its inner iterations (after one that did not, from W^n: the
  // extrapolation of an unconverged level blew up a separated SA run at 16 deg,
  // studies/cfd-validation/RESULTS.md).
  bool extrapolate = true;
  void Validate() const;  // InputError naming the field (as "cfd.<field>").
};

struct PhysicalStepRecord {
  int step = 0;       // 1, 2, ...
  double time = 0.0;  // At the end of the step, c / U_inf.
  int inner_iterations = 0;
  bool inner_converged = false;
  double inner_drop = 0.0;  // Reached: max over equations of last / first inner residual.
  bool diverged = false;
  // For a divergence (NaN/Inf, or the sum of the mean-flow RMS residuals above
  // SolverOptions::divergence_factor times its value at the step's first inner iteration):
  // where (step, inner iteration, cell).
  std::string message;
  Loads loads;
};

class FlowSolver {
 public:
  // `grid` in any length unit; `chord` in that unit (the grid is scaled by 1 / chord).
  FlowSolver(const StructuredGrid& grid, double chord, const FlowConditions& conditions,
             const SolverOptions& options);

  // Free stream everywhere (and the free-stream turbulence).
  void InitialiseFreeStream();

  // Pseudo-time iterations to a steady state. `progress(iteration, record)` is called every
  // iteration if set (for progress bars; may be empty).
  SteadySummary SolveSteady(const std::function<void(const IterationRecord&)>& progress = nullptr);

  // One implicit pseudo-time iteration at the given CFL; returns its record (residuals before
  // the update, loads after it). Throws nothing; NaN shows in the record.
  IterationRecord Iterate(double cfl);

  // Loads with the moment about FlowConditions::moment_reference, or about `reference`.
  Loads ComputeLoads() const { return ComputeLoads(conditions_.moment_reference); }
  Loads ComputeLoads(const Eigen::Vector2d& reference) const;
  WallDistribution ComputeWallDistribution() const;

  // The mean-flow residual R(W) (sum of the face fluxes out of each cell, per cell, not divided
  // by the volume; in time-accurate mode plus the physical time term), (ni * nj) x 3, cell (i, j)
  // at row i + ni * j. Ghosts are refreshed first.
  Eigen::MatrixXd Residual();

  // Cell state access (nondimensional), 0 <= i < ni, 0 <= j < nj.
  Eigen::Vector3d State(int i, int j) const { return w_[P(i, j)]; }
  void SetState(int i, int j, const Eigen::Vector3d& w) { w_[P(i, j)] = w; }
  TurbulenceState Turbulence(int i, int j) const { return t_[P(i, j)]; }
  double EddyViscosityAt(int i, int j) const { return nu_t_[P(i, j)]; }
  Eigen::Vector2d CellCentre(int i, int j) const { return centre_[P(i, j)]; }
  double CellVolume(int i, int j) const { return volume_[P(i, j)]; }
  const Eigen::MatrixXd& WallDistances() const { return wall_distance_; }
  int ni() const { return ni_; }
  int nj() const { return nj_; }
  const StructuredGrid& grid() const { return grid_; }  // Scaled to chord 1.
  // Takes the cell states (mean flow and turbulence) and the circulation of another solver on
  // the same grid (a warm start, e.g. the previous angle of a polar), and the reference of its
  // residual drop: SolveSteady measures the drop from the larger of its own first residuals and
  // the other's reference, so that a warm start converges to the same absolute residual as a
  // cold one. Measured from its own first residuals, already small, the same drop asked for a
  // residual 10-100 times smaller: warm-started points of the NACA 0012 family stopped at a drop
  // of 1e-5-1e-4 after 3000 iterations with the loads those of the converged cold start to 4-5
  // digits (studies/cfd-validation, 2026-12-14).
  void CopyStateFrom(const FlowSolver& other);
  const FlowConditions& conditions() const { return conditions_; }
  const SolverOptions& options() const { return options_; }
  bool viscous() const { return options_.model != TurbulenceModel::kEuler; }

  // Time-accurate mode. StartUnsteady makes the current state and grid time level 0; each Step
  // moves the grid to `next` (same topology, chord units; e.g. GridDeformation::Deform of grid()
  // as it was at StartUnsteady), the wall with the rigid section `motion` about `pivot` at the new
  // time, and iterates the step to inner convergence. Grid fluxes from the faces' swept areas in
  // the BDF2-consistent combination, so the discrete GCL holds exactly (a uniform flow stays
  // uniform). The wall distances stay those of the grid at construction (the cells near the wall
  // move rigidly with it).
  void StartUnsteady(const DualTimeOptions& options);
  PhysicalStepRecord Step(const StructuredGrid& next, const SectionMotion& motion,
                          const Eigen::Vector2d& pivot);
  // The first half of Step: the new time level's grid, grid fluxes and wall velocity, no
  // iterations (the state is still level n's).
  void MoveGrid(const StructuredGrid& next, const SectionMotion& motion,
                const Eigen::Vector2d& pivot);
  // The second half: the inner iterations of the open step to inner convergence; the record's
  // loads about conditions().moment_reference.
  PhysicalStepRecord IterateStep();
  // Within an open step (after MoveGrid), moves its new time level to another grid and wall
  // motion without shifting the time levels: the strongly coupled sub-iterations, where the
  // structure corrects the motion of the step. The grid fluxes are recomputed from level n's
  // grid, so the GCL holds for the final position; the state is kept as the next start.
  void RetargetGrid(const StructuredGrid& next, const SectionMotion& motion,
                    const Eigen::Vector2d& pivot);
  double time() const { return time_; }
  int step() const { return step_; }
  bool unsteady() const { return unsteady_; }
  // Checkpoints: the whole time-accurate state (grid, time levels, grid fluxes, circulation) in
  // binary; a solver built with the same grid, conditions and options that loads it continues
  // bit for bit as the one that saved it. LoadState throws InputError(where, ...) for a file of
  // another grid, model or version.
  void SaveState(std::ostream& os) const;
  void LoadState(std::istream& is, const std::string& where);

  // Free-stream state at a point (with the point-vortex correction for the current circulation).
  Eigen::Vector3d FarFieldState(const Eigen::Vector2d& x) const;

 private:
  struct FaceJacobian {
    Eigen::Matrix3d left = Eigen::Matrix3d::Zero();   // d(F |S|)/dW_left
    Eigen::Matrix3d right = Eigen::Matrix3d::Zero();  // d(F |S|)/dW_right
  };
  struct NodeStencil {
    std::array<int, 4> cell{};  // Padded cell indices.
    std::array<double, 4> weight{};
    int count = 0;
    bool wall = false;  // Velocity = wall velocity, turbulence = wall value.
  };

  int P(int i, int j) const { return (i + 2) + (ni_ + 4) * (j + 2); }  // Padded index.
  bool IsWall(int i) const { return !grid_.IsWakeCutFace(i); }

  struct LineCell {
    int c, i, j;
    bool down;  // Visited towards -j (the partner column of a wake line): sub = north.
  };
  struct LineUnit {
    std::vector<LineCell> cells;
  };
  void AddMeanFlowTimeTerms();
  double TimeCoefficient() const;  // d(V W)/dt = (a0 V W - (V W)^n ...) / dt: a0 / dt.
  void BuildGeometry();
  void UpdateMetrics();
  // `trailing_edges_together`: both trailing edges (and the wake) in the same half of the C
  // (k-eps in dual time, see the definition); otherwise the halves meet at the upper TE.
  void BuildLineUnits(bool trailing_edges_together = false);
  // k-eps: u_tau = sqrt(|tau_w|) of every wall face from the current mean flow.
  void UpdateFrictionVelocity();
  void BuildNodeStencils();
  void FillGhosts();
  Eigen::Vector3d NodeState(int i, int j) const;
  double NodeTurbulence(int i, int j, int k) const;
  void UpdateEddyViscosity();
  double FaceNuEff(int l, int r) const;

  // Flux (F - F_v) |S| through an interior or far-field face between the padded cells l and r,
  // ll and rr the next ones along the grid line (ll < 0: first order), with its frozen-|A|
  // Jacobians; viscous if `diamond` (then node_a, node_b are the face's node states).
  Eigen::Vector3d FaceFlux(int ll, int l, int r, int rr, const Eigen::Vector2d& n, double len,
                           double vg, const DiamondWeights* diamond, const Eigen::Vector3d& node_a,
                           const Eigen::Vector3d& node_b, Eigen::Matrix3d* dl,
                           Eigen::Matrix3d* dr) const;
  // Viscous flux tau . n (per unit length, n into the fluid) at wall face i; zero for Euler.
  Eigen::Vector3d WallViscousFlux(int i) const;
  // Mean-flow residual into res_ (padded), and if `jacobian`, the face Jacobians.
  void AssembleMeanFlow(bool jacobian);
  void ComputeTimeSteps(double cfl);
  void SolveMeanFlowLines();
  void TurbulenceIteration(double cfl, std::array<double, 2>* residual);
  // The first cell with a non-finite state (mean flow or turbulence), if any: the cheap test of
  // every iteration.
  bool NonFiniteCell(int* i, int* j) const;
  // Where a divergence is reported: a cell with a non-finite state, else the one with the
  // largest |R| / V (res_ as assembled); returns whether the state there is non-finite.
  bool WorstCell(int* i, int* j) const;
  void ComputeCellGradients();

  StructuredGrid grid_;  // Scaled to chord 1.
  FlowConditions conditions_;
  SolverOptions options_;
  int ni_, nj_;
  Eigen::Vector2d u_inf_;
  double nu_ = 0.0;
  double circulation_ = 0.0;  // Gamma of the point vortex (clockwise positive).

  // Geometry (padded cell arrays; faces: i-faces (ni+1) x nj at i + (ni+1) j, j-faces
  // ni x (nj+1) at i + ni j).
  std::vector<Eigen::Vector2d> centre_;
  std::vector<double> volume_;
  std::vector<Eigen::Vector2d> normal_i_, normal_j_;  // Unit normals.
  std::vector<double> length_i_, length_j_;
  std::vector<double> vg_i_, vg_j_;             // Normal grid speeds (zero: steady).
  std::vector<Eigen::Vector2d> wall_velocity_;  // Per i of the j = 0 row.
  std::vector<DiamondWeights> diamond_i_, diamond_j_;
  std::vector<NodeStencil> nodes_;  // (ni+1) x (nj+1), i + (ni+1) j.
  Eigen::MatrixXd wall_distance_;   // ni x nj.
  std::vector<int> nearest_wall_;   // Wall face (i of the j = 0 row) nearest each cell (k-eps).
  // u_tau per wall face (k-eps only): of the current mean flow in steady iterations, of the last
  // physical time level (W^n) in dual time (see TurbulenceIteration).
  std::vector<double> wall_friction_velocity_;

  // State (padded).
  std::vector<Eigen::Vector3d> w_, dw_, res_;
  std::vector<TurbulenceState> t_;
  std::vector<double> nu_t_;
  std::vector<double> dtau_;
  std::vector<Eigen::Matrix2d> grad_u_;  // Cell velocity gradients.
  std::vector<std::array<Eigen::Vector2d, 2>> grad_t_;

  // Implicit operator per cell: diagonal and the four neighbours (south at j = 0 in the wake is
  // the cell across the cut).
  std::vector<Eigen::Matrix3d> diag_, west_, east_, south_, north_;
  std::vector<FaceJacobian> jac_i_, jac_j_;
  // Time-accurate mode: levels n and n-1 (padded states, volumes), swept areas of the last step.
  bool unsteady_ = false, bdf2_ = false;
  DualTimeOptions dual_;
  double time_ = 0.0;
  int step_ = 0;
  std::vector<Eigen::Vector3d> w_n_, w_nm1_;
  std::vector<TurbulenceState> t_n_, t_nm1_;
  std::vector<double> volume_n_, volume_nm1_;
  SweptAreas swept_previous_;  // Of the open (or last) step: level n to n + 1.
  SweptAreas swept_before_;    // Of the step before it (the BDF2 combination).
  StructuredGrid grid_n_;      // Level n's grid while a step is open.
  bool step_open_ = false;     // MoveGrid has opened a step (RetargetGrid may follow).
  bool last_step_converged_ = true;  // The last IterateStep converged (extrapolate the next).
  std::array<double, 3> steady_reference_{};  // Of the last SolveSteady (the inner floor).
  std::array<double, 3> inherited_reference_{};  // From CopyStateFrom (the steady drop's).
  void PlaceNewLevel(const StructuredGrid& next, const SectionMotion& motion,
                     const Eigen::Vector2d& pivot);
  // Line units of the implicit solves, the half of the C (thread) of each, and each column's half.
  std::vector<LineUnit> units_;
  std::array<std::vector<int>, 2> part_units_;
  std::vector<int> column_part_;
};

}  // namespace lcokit::cfd
