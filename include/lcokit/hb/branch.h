// Bifurcation analysis of a parametric system y' = f(y, lambda): the equilibrium branch with
// its linear stability and Hopf points, and branches of limit cycles by harmonic balance and
// pseudo-arclength continuation, with folds, Floquet stability (Hill's method) and the
// classification of stability losses.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "lcokit/continuation/continuation.h"
#include "lcokit/core/ode_system.h"
#include "lcokit/hb/harmonic_balance.h"

namespace lcokit::hb {

struct BranchOptions {
  double lambda_min = 0.0;  // The range followed.
  double lambda_max = 1.0;
  int harmonics = 0;      // 0 = adaptive from the decay of the harmonic content.
  int min_harmonics = 3;  // Adaptive search range.
  int max_harmonics = 25;
  double truncation_tolerance = 1e-3;  // Target |c_H| / max |c_k| for adaptive harmonics.
  int time_samples = 0;                // 0 = adaptive: the aliasing rule, doubled until resolved.
  int max_time_samples = 8192;
  // Residual of a solution re-evaluated at 2N samples, relative to the balanced terms
  // (max |omega k Y_k|): N doubles until it is below this.
  double aliasing_tolerance = 1e-6;
  int nonlinearity_degree = 5;         // For the aliasing rule.
  int phase_state = 1;                 // Pinned state (NATA: pitch).
  double stability_tolerance = 1e-6;   // |multiplier| above 1 + this is unstable.
  double min_amplitude = 1e-5;         // Branch ends when the phase state's amplitude falls below.
  double max_amplitude = 1e300;        // ... or exceeds this (the model's valid region).
  // Steps, points, Newton settings. Chord steps on (a harmonic-balance Jacobian costs about
  // four residuals; along a branch the tangent's factorisation serves the next corrector).
  continuation::Options continuation = [] {
    continuation::Options o;
    o.newton.chord_contraction = 0.25;
    return o;
  }();
  std::function<void(double lambda)> progress;  // Called at each accepted point.
};

struct EquilibriumPoint {
  double lambda = 0.0;
  Eigen::VectorXd y;
  Eigen::VectorXcd eigenvalues;  // Of df/dy.
  double max_real_part = 0.0;
  bool stable = false;
};

struct HopfPoint {
  double lambda = 0.0;
  double omega = 0.0;            // Imaginary part of the critical pair, rad/s.
  Eigen::VectorXd y;             // Equilibrium.
  Eigen::VectorXcd eigenvector;  // For the eigenvalue +i omega.
  bool located = false;
};

// A real eigenvalue of the equilibrium crossing zero: static divergence (a pitchfork for a
// symmetric section) or a fold of equilibria.
struct DivergencePoint {
  double lambda = 0.0;
  bool located = false;
};

struct EquilibriumBranch {
  std::vector<EquilibriumPoint> points;
  std::vector<HopfPoint> hopf;
  std::vector<DivergencePoint> divergence;
  continuation::Summary summary;
};

// Follows the equilibria from a guess y0 at lambda_min to lambda_max and locates every Hopf
// point (a complex pair crossing the imaginary axis) by secant iterations on its real part.
EquilibriumBranch FollowEquilibria(const ParametricSystem& system, const Eigen::VectorXd& y0,
                                   const BranchOptions& options);

struct CyclePoint {
  double lambda = 0.0;
  double omega = 0.0;             // rad/s.
  Eigen::VectorXd x;              // Harmonic-balance unknowns (coefficients, omega).
  std::vector<double> amplitude;  // Half peak-to-peak of each state.
  std::vector<double> mean;       // Mean of each state.
  Eigen::MatrixXd harmonic;       // |c_k| of each state (n x H).
  Floquet floquet;
  double truncation = 0.0;
};

struct SpecialPoint {
  std::string type;  // "fold", "hopf", "period-doubling", "neimark-sacker"
  double lambda = 0.0;
  double frequency_hz = 0.0;
  double amplitude = 0.0;           // Phase state's half peak-to-peak there.
  bool located = false;             // Located precisely (folds, Hopf), or bracketed only.
  std::complex<double> multiplier;  // The crossing multiplier (stability changes).
};

struct CycleBranch {
  std::string origin;              // How the branch was started.
  std::vector<CyclePoint> points;  // Ordered along the branch.
  std::vector<SpecialPoint> special;
  int harmonics = 0;
  int time_samples = 0;
  double max_truncation = 0.0;  // Largest truncation estimate along the branch.
  double max_aliasing_residual = 0.0;
  std::vector<std::string> messages;  // One per continuation leg: how it ended.
  bool ok = true;                     // False if a leg lost the branch (step too small, start).
  int newton_iterations = 0;
  int rejected_steps = 0;
};

// One period of a marched cycle: n x M samples from t = 0 to one sample before the period.
struct PeriodSamples {
  Eigen::MatrixXd samples;
  double omega = 0.0;
};

// One period of a marched trajectory from the upward crossing `t_start`, resampled (linear
// interpolation) at `m` equispaced points: the seed of a branch of cycles.
PeriodSamples PeriodFromTrajectory(const std::vector<double>& t,
                                   const std::vector<Eigen::VectorXd>& y, double t_start,
                                   double period, int m = 256);

// The last full period of a marched record, for a seed without the cycle analysis of
// march::AnalyzeLco: between the last two upward crossings of `state` through the mean of the
// last half of the record (crossing times linearly interpolated), resampled at m points. Throws
// std::invalid_argument if the last half has fewer than two crossings.
PeriodSamples LastPeriodOfTrajectory(const std::vector<double>& t,
                                     const std::vector<Eigen::VectorXd>& y, int state, int m = 256);

// The branch of cycles through a known cycle at lambda0, followed both ways.
CycleBranch FollowCycles(const ParametricSystem& system, const PeriodSamples& seed, double lambda0,
                         const BranchOptions& options);

// The branch of cycles born at a Hopf point, followed away from it.
CycleBranch FollowCyclesFromHopf(const ParametricSystem& system, const HopfPoint& hopf,
                                 const BranchOptions& options);

// The harmonics and time samples chosen adaptively (or as given) for the solution near x
// (unknowns for `harmonics`) at lambda; returns the converged unknowns for the chosen sizes.
struct Discretisation {
  int harmonics = 0;
  int time_samples = 0;
  Eigen::VectorXd x;
  double truncation = 0.0;
  double aliasing_residual = 0.0;
  bool converged = false;
  std::string message;
};
Discretisation ChooseDiscretisation(const ParametricSystem& system, const PeriodSamples& seed,
                                    double lambda, const BranchOptions& options);

}  // namespace lcokit::hb
