// Pseudo-arclength continuation of the solutions of R(x, lambda) = 0, R: R^(m+1) -> R^m, and
// Newton's method with a backtracking line search. The core sees only a residual and its
// Jacobian, so it serves equilibria, harmonic balance and later problems alike.
//
// Along the branch z(s) = (x(s), lambda(s)), parameterised by (weighted) arclength s, each step
//   predictor  z_p = z_k + h t_k            (t_k the unit tangent: J t = 0, oriented)
//   corrector  R(z) = 0,  t_k . W (z - z_p) = 0
// with the step h adapted to the corrector's Newton count. A fold (turning point in lambda) is
// where the tangent's lambda component changes sign; it is located by regula falsi on that
// component along the arclength. See Allgower & Georg, "Introduction to Numerical Continuation
// Methods", or Seydel, "Practical Bifurcation and Stability Analysis".
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace lcokit::continuation {

class Problem {
 public:
  virtual ~Problem() = default;
  // m: number of equations (= unknowns x excluding lambda).
  virtual int size() const = 0;
  // R(x, lambda). False if not computable there (the caller backtracks).
  virtual bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const = 0;
  // dR/dx (m x m) and dR/dlambda (m), exact.
  virtual bool Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* jx,
                        Eigen::VectorXd* jlambda) const = 0;
  // Weights of the unknowns (m) and of lambda in the arclength (scaling). Default 1.
  virtual Eigen::VectorXd Weights() const { return Eigen::VectorXd::Ones(size()); }
  virtual double ParameterWeight() const { return 1.0; }
};

enum class NewtonStatus { kConverged, kNoConvergence, kDiverged, kSingular };
std::string ToString(NewtonStatus status);

struct NewtonOptions {
  int max_iterations = 25;        // Newton steps before giving up.
  double residual_tolerance = 1e-9;  // Max-norm of R at convergence.
  double step_tolerance = 1e-11;  // Max-norm of the last step, relative to 1 + |x|.
  bool line_search = true;        // Backtrack (halving) while the residual norm grows.
  int max_backtracks = 12;
  // Chord steps: a factorised Jacobian (from an earlier iteration, or handed over from a
  // neighbouring solution) is reused while each step shrinks the residual max-norm by at least
  // this factor; a step that does not is discarded and the Jacobian refactorised at the current
  // iterate (a plain Newton step, with the line search). 0 = plain Newton throughout. The
  // converged solution meets the same residual_tolerance either way.
  double chord_contraction = 0.0;
  void Validate() const;
};

// A factorised Jacobian handed from one Newton solve to the next (chord steps), e.g. along a
// grid of parameter values or from a branch point's tangent to the next corrector.
struct Factorisation {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  bool valid = false;
};

struct NewtonSummary {
  NewtonStatus status = NewtonStatus::kNoConvergence;
  int iterations = 0;          // Steps taken (Newton and chord).
  int factorisations = 0;      // Jacobians evaluated and factorised.
  double residual_norm = 0.0;  // Max-norm at exit.
  bool converged() const { return status == NewtonStatus::kConverged; }
};

// Solves R(x, lambda) = 0 for x at fixed lambda, from the guess in *x. With `chord` (in: a
// factorisation to start from, if valid and of the right size; out: the last one used), the
// Jacobian is reused across calls.
NewtonSummary SolveAtFixedParameter(const Problem& problem, double lambda, Eigen::VectorXd* x,
                                    const NewtonOptions& options = {},
                                    Factorisation* chord = nullptr);

struct Point {
  Eigen::VectorXd x;
  double lambda = 0.0;
  Eigen::VectorXd tangent;  // (dx/ds, dlambda/ds), unit in the weighted norm.
  int newton_iterations = 0;
  double step = 0.0;        // Arclength step that led here.
};

struct Fold {
  Point point;              // Located fold (tangent lambda component ~ 0).
  int after_index = 0;      // Between branch points after_index and after_index + 1.
  bool located = false;     // False if the location did not converge (point is a bracket end).
};

enum class Termination {
  kReachedBoundary,  // lambda left [lambda_min, lambda_max], or the stop callback said so.
  kMaxPoints,
  kStepTooSmall,     // The corrector failed even at min_step: the branch is lost here.
  kStartFailed,      // The start point did not converge.
};
std::string ToString(Termination termination);

struct Options {
  double initial_step = 0.1;   // Arclength of the first step.
  double min_step = 1e-6;      // Below this the branch is declared lost.
  double max_step = 1.0;
  double growth = 1.5;         // Step factor after an easy corrector.
  int easy_iterations = 3;     // Corrector Newton steps counted as easy (a chord step: 1/4).
  int max_points = 500;
  double lambda_min = -1e300;  // The branch ends when lambda leaves [lambda_min, lambda_max].
  double lambda_max = 1e300;
  int direction = +1;          // Initial direction in lambda (+1 / -1) when no tangent is given.
  bool locate_folds = true;
  double fold_tolerance = 1e-8;  // |dlambda/ds| at a located fold.
  NewtonOptions newton;        // Corrector settings.
  // Called at every accepted point; return false to stop (kReachedBoundary).
  std::function<bool(const Point&)> accept;
  void Validate() const;
};

struct Summary {
  Termination termination = Termination::kMaxPoints;
  std::string message;
  std::vector<Point> points;
  std::vector<Fold> folds;
  int rejected_steps = 0;
  int newton_iterations = 0;
  double min_step_used = 0.0;
};

// Follows the branch through (x0, lambda0), which must (nearly) solve R = 0. If
// `initial_tangent` is non-empty (size m+1) it sets the first direction (e.g. the Hopf
// eigenvector for a branch of cycles), else the tangent's lambda component has the sign of
// options.direction.
Summary Continue(const Problem& problem, const Eigen::VectorXd& x0, double lambda0,
                 const Options& options, const Eigen::VectorXd& initial_tangent = {});

// Unit tangent (weighted) at (x, lambda), oriented to have a positive dot product with
// `orientation` (size m+1). False if the Jacobian is not computable.
// With `factorisation`, the LU of the bordered matrix [J; orientation^T W] is kept there (the
// next corrector's chord matrix).
bool Tangent(const Problem& problem, const Eigen::VectorXd& x, double lambda,
             const Eigen::VectorXd& orientation, Eigen::VectorXd* tangent,
             Factorisation* factorisation = nullptr);

}  // namespace lcokit::continuation
