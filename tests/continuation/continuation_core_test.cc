// Pseudo-arclength continuation and Newton's method on problems whose answers are known in
// closed form: the S-curve x^3 - x - lambda = 0 with its two folds, a branch that ends (the
// residual is not computable beyond lambda = 1/2), an equation without real roots, the
// quadratic convergence of Newton on x^2 = 2 + lambda, and atan(x) = 0, where the full Newton
// step from x0 = 2 overshoots and diverges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "lcokit/continuation/continuation.h"

namespace lcokit::continuation {
namespace {

bool Verbose() { return std::getenv("LCOKIT_VERBOSE") != nullptr; }

// R(x, lambda) = x^3 - x - lambda. Folds (dlambda/dx = 3 x^2 - 1 = 0) at x = -+1/sqrt(3),
// lambda = +-2 / (3 sqrt(3)).
class SCurve final : public Problem {
 public:
  int size() const override { return 1; }
  bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const override {
    r->resize(1);
    (*r)[0] = x[0] * x[0] * x[0] - x[0] - lambda;
    return true;
  }
  bool Jacobian(const Eigen::VectorXd& x, double, Eigen::MatrixXd* jx,
                Eigen::VectorXd* jl) const override {
    jx->resize(1, 1);
    (*jx)(0, 0) = 3.0 * x[0] * x[0] - 1.0;
    jl->resize(1);
    (*jl)[0] = -1.0;
    return true;
  }
};

// R = (x0 - lambda, x1 - x0^2): the parabola x1 = lambda^2 over lambda, whose residual cannot be
// computed for lambda > 1/2 (Residual and Jacobian return false there): the branch ends.
class EndingBranch final : public Problem {
 public:
  static constexpr double kEnd = 0.5;
  int size() const override { return 2; }
  bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const override {
    if (lambda > kEnd) return false;
    r->resize(2);
    (*r)[0] = x[0] - lambda;
    (*r)[1] = x[1] - x[0] * x[0];
    return true;
  }
  bool Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* jx,
                Eigen::VectorXd* jl) const override {
    if (lambda > kEnd) return false;
    *jx = Eigen::Matrix2d{{1.0, 0.0}, {-2.0 * x[0], 1.0}};
    *jl = Eigen::Vector2d(-1.0, 0.0);
    return true;
  }
};

// R = x^2 + 1 + lambda^2: no real solution anywhere.
class NoRoot final : public Problem {
 public:
  int size() const override { return 1; }
  bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const override {
    r->resize(1);
    (*r)[0] = x[0] * x[0] + 1.0 + lambda * lambda;
    return true;
  }
  bool Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* jx,
                Eigen::VectorXd* jl) const override {
    jx->resize(1, 1);
    (*jx)(0, 0) = 2.0 * x[0];
    jl->resize(1);
    (*jl)[0] = 2.0 * lambda;
    return true;
  }
};

// R = x^2 - 2 - lambda.
class SquareRoot final : public Problem {
 public:
  int size() const override { return 1; }
  bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const override {
    r->resize(1);
    (*r)[0] = x[0] * x[0] - 2.0 - lambda;
    return true;
  }
  bool Jacobian(const Eigen::VectorXd& x, double, Eigen::MatrixXd* jx,
                Eigen::VectorXd* jl) const override {
    jx->resize(1, 1);
    (*jx)(0, 0) = 2.0 * x[0];
    jl->resize(1);
    (*jl)[0] = -1.0;
    return true;
  }
};

// R = atan(x) - lambda.
class Arctangent final : public Problem {
 public:
  int size() const override { return 1; }
  bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const override {
    r->resize(1);
    (*r)[0] = std::atan(x[0]) - lambda;
    return true;
  }
  bool Jacobian(const Eigen::VectorXd& x, double, Eigen::MatrixXd* jx,
                Eigen::VectorXd* jl) const override {
    jx->resize(1, 1);
    (*jx)(0, 0) = 1.0 / (1.0 + x[0] * x[0]);
    jl->resize(1);
    (*jl)[0] = -1.0;
    return true;
  }
};

// The curve x1 = sin(x0) in the plane lambda = 0, with the equations mixed as a harmonic-balance
// system mixes them: R1 = x1 - sin x0 + lambda x0, R2 = lambda (2 + cos(x0 x1)) + 0.7 R1.
// R = 0 forces lambda = 0: the branch is "vertical" (dlambda/ds = 0 everywhere), like a family
// of periodic orbits of a conservative system in its unfolding parameter.
class VerticalBranch final : public Problem {
 public:
  int size() const override { return 2; }
  bool Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const override {
    r->resize(2);
    (*r)[0] = x[1] - std::sin(x[0]) + lambda * x[0];
    (*r)[1] = lambda * (2.0 + std::cos(x[0] * x[1])) + 0.7 * (*r)[0];
    return true;
  }
  bool Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* jx,
                Eigen::VectorXd* jl) const override {
    const double s = std::sin(x[0] * x[1]);
    jx->resize(2, 2);
    (*jx)(0, 0) = -std::cos(x[0]) + lambda;
    (*jx)(0, 1) = 1.0;
    (*jx)(1, 0) = -lambda * s * x[1] + 0.7 * (*jx)(0, 0);
    (*jx)(1, 1) = -lambda * s * x[0] + 0.7;
    jl->resize(2);
    (*jl)[0] = x[0];
    (*jl)[1] = 2.0 + std::cos(x[0] * x[1]) + 0.7 * x[0];
    return true;
  }
};

double ResidualNorm(const Problem& p, const Eigen::VectorXd& x, double lambda) {
  Eigen::VectorXd r;
  EXPECT_TRUE(p.Residual(x, lambda, &r));
  return r.cwiseAbs().maxCoeff();
}

TEST(Continuation, SCurvePassesAndLocatesBothFolds) {
  const SCurve problem;
  Options o;
  o.lambda_min = -1.0;
  o.lambda_max = 1.0;
  o.initial_step = 0.05;
  o.max_step = 0.2;
  // Start on the lower branch at lambda = -1: x^3 - x + 1 = 0, x = -1.3247...
  const Summary s = Continue(problem, Eigen::VectorXd::Constant(1, -1.3), -1.0, o);
  ASSERT_EQ(s.termination, Termination::kReachedBoundary) << s.message;
  // Ended beyond lambda_max, on the upper branch (the real root of x^3 - x - lambda there
  // is x > 1/sqrt(3)).
  EXPECT_GT(s.points.back().lambda, o.lambda_max);
  EXPECT_GT(s.points.back().x[0], 1.0);
  for (const Point& p : s.points) {
    // The corrector converged at every point: |R| below the Newton residual tolerance.
    EXPECT_LE(ResidualNorm(problem, p.x, p.lambda), o.newton.residual_tolerance)
        << "x " << p.x[0] << " lambda " << p.lambda;
  }
  ASSERT_EQ(s.folds.size(), 2u);
  const double x_fold = 1.0 / std::sqrt(3.0), l_fold = 2.0 / (3.0 * std::sqrt(3.0));
  // Lower branch first: the fold at x = -1/sqrt(3), lambda = +2/(3 sqrt 3), then the other.
  const double expected_x[2] = {-x_fold, x_fold}, expected_l[2] = {l_fold, -l_fold};
  for (int i = 0; i < 2; ++i) {
    const Fold& f = s.folds[i];
    EXPECT_TRUE(f.located);
    // Located where |dlambda/ds| < fold_tolerance = 1e-8. Along the curve dlambda/ds ~
    // 6 x* (x - x*) / sqrt(1 + 0) ~ 3.5 (x - x*) near the fold, so |x - x*| < 3e-9, and
    // lambda - lambda* = 3 x* (x - x*)^2 ~ 1e-17: 1e-8 in x and 1e-12 in lambda are safe
    // bounds that still fail for a fold taken at a bracketing branch point (|x - x*| ~ 0.1).
    EXPECT_NEAR(f.point.x[0], expected_x[i], 1e-8);
    EXPECT_NEAR(f.point.lambda, expected_l[i], 1e-12);
    EXPECT_NEAR(f.point.tangent[1], 0.0, o.fold_tolerance);
    EXPECT_LE(ResidualNorm(problem, f.point.x, f.point.lambda), o.newton.residual_tolerance);
    // The fold lies between the branch points that bracket it.
    ASSERT_LT(f.after_index + 1, static_cast<int>(s.points.size()));
    const double xa = s.points[f.after_index].x[0], xb = s.points[f.after_index + 1].x[0];
    EXPECT_LE(std::min(xa, xb), f.point.x[0]);
    EXPECT_GE(std::max(xa, xb), f.point.x[0]);
    if (Verbose()) {
      std::printf("fold %d: x error %.3g, lambda error %.3g, tangent lambda %.3g\n", i,
                  f.point.x[0] - expected_x[i], f.point.lambda - expected_l[i], f.point.tangent[1]);
    }
  }
  // The branch was traced as a curve: x increases monotonically along it (x is a global
  // parameter of the S-curve), and every point on the middle branch was visited.
  int middle = 0;
  for (std::size_t i = 1; i < s.points.size(); ++i) {
    EXPECT_GT(s.points[i].x[0], s.points[i - 1].x[0]);
    if (std::abs(s.points[i].x[0]) < x_fold) ++middle;
  }
  EXPECT_GE(middle, 3);
}

// A branch along which lambda is constant has no turning point: the sign of a tangent
// component that is zero up to rounding (~1e-17) is noise and must not be read as a fold.
TEST(Continuation, VerticalBranchHasNoFolds) {
  const VerticalBranch problem;
  Options o;
  o.max_points = 200;
  o.max_step = 0.2;
  Eigen::VectorXd tangent(3);
  tangent << 1.0, 1.0, 0.0;  // (dx0, dx1, dlambda) at x = 0, where x1 = sin x0 has slope 1.
  const Summary s = Continue(problem, Eigen::Vector2d::Zero(), 0.0, o, tangent);
  EXPECT_EQ(s.termination, Termination::kMaxPoints) << s.message;
  ASSERT_EQ(s.points.size(), 200u);
  double max_lambda = 0.0, max_tangent_lambda = 0.0;
  for (const Point& p : s.points) {
    max_lambda = std::max(max_lambda, std::abs(p.lambda));
    max_tangent_lambda = std::max(max_tangent_lambda, std::abs(p.tangent[2]));
    EXPECT_LE(ResidualNorm(problem, p.x, p.lambda), o.newton.residual_tolerance);
  }
  // lambda = 0 to the Newton tolerance, and the branch went on along the curve (x0 grows by
  // about max_step per point once the step has grown).
  EXPECT_LT(max_lambda, o.newton.residual_tolerance);
  EXPECT_GT(s.points.back().x[0], 10.0);
  EXPECT_TRUE(s.folds.empty()) << s.folds.size() << " folds reported, the first at lambda "
                               << s.folds.front().point.lambda << "; max |dlambda/ds| "
                               << max_tangent_lambda;
}

TEST(Continuation, ReachedBoundaryWhenLambdaLeavesTheRange) {
  const SCurve problem;
  Options o;
  o.lambda_min = -1.0;
  o.lambda_max = 0.2;  // Below the first fold (0.385): the branch leaves through lambda_max.
  o.max_step = 0.1;
  const Summary s = Continue(problem, Eigen::VectorXd::Constant(1, -1.3), -1.0, o);
  EXPECT_EQ(s.termination, Termination::kReachedBoundary) << s.message;
  EXPECT_TRUE(s.folds.empty());
  EXPECT_GT(s.points.back().lambda, 0.2);
  // Only the last point is outside the range.
  for (std::size_t i = 0; i + 1 < s.points.size(); ++i) EXPECT_LE(s.points[i].lambda, 0.2);
  // Going down instead leaves through lambda_min.
  o.direction = -1;
  o.lambda_min = -2.0;
  const Summary d = Continue(problem, Eigen::VectorXd::Constant(1, -1.3), -1.0, o);
  EXPECT_EQ(d.termination, Termination::kReachedBoundary) << d.message;
  EXPECT_LT(d.points.back().lambda, -2.0);
}

TEST(Continuation, BranchEndIsReportedAsStepTooSmall) {
  const EndingBranch problem;
  Options o;
  o.lambda_min = -1.0;
  o.lambda_max = 1.0;  // The branch ends at 0.5, inside the range.
  o.max_points = 10000;
  const Summary s = Continue(problem, Eigen::Vector2d(0.0, 0.0), 0.0, o);
  ASSERT_EQ(s.termination, Termination::kStepTooSmall) << s.message;
  EXPECT_FALSE(s.message.empty());
  EXPECT_LT(s.min_step_used, o.min_step);
  EXPECT_GT(s.rejected_steps, 0);
  // The branch was followed up to its end, no silent gap: the last accepted point is within
  // a few minimum steps of lambda = 0.5: a step of arclength h moves lambda by about
  // h / sqrt(2 + 4 lambda^2) < h, and the last step tried (and failed because it crossed 0.5)
  // was below 2 min_step, so the gap is below 2 min_step; 4 min_step leaves a margin for the
  // corrector's motion off the predicted line.
  const Point& last = s.points.back();
  EXPECT_LE(last.lambda, EndingBranch::kEnd);
  EXPECT_GT(last.lambda, EndingBranch::kEnd - 4.0 * o.min_step);
  if (Verbose()) {
    std::printf("branch end: gap %.3g, %zu points, %d rejected, message: %s\n",
                EndingBranch::kEnd - last.lambda, s.points.size(), s.rejected_steps,
                s.message.c_str());
  }
  // Every accepted point is on the branch, in order of increasing lambda.
  for (std::size_t i = 1; i < s.points.size(); ++i) {
    EXPECT_GT(s.points[i].lambda, s.points[i - 1].lambda);
    EXPECT_LE(ResidualNorm(problem, s.points[i].x, s.points[i].lambda),
              o.newton.residual_tolerance);
  }
}

TEST(Continuation, UnsolvableStartIsReported) {
  const NoRoot problem;
  const Summary s = Continue(problem, Eigen::VectorXd::Constant(1, 0.5), 0.0, Options{});
  EXPECT_EQ(s.termination, Termination::kStartFailed);
  EXPECT_TRUE(s.points.empty());
  EXPECT_NE(s.message.find("start point"), std::string::npos) << s.message;
}

// Newton on x^2 - 2 = 0 from x0 = 3: the full step gives exactly r_{k+1} = r_k^2 / (4 x_k^2)
// (r = x^2 - 2), the quadratic convergence of Newton's method with the constant 1/8 at the
// root. Iterates are obtained by capping max_iterations at k.
TEST(Newton, ConvergesQuadraticallyOnASmoothProblem) {
  const SquareRoot problem;
  NewtonOptions o;
  o.residual_tolerance = 1e-14;  // Run to the roundoff floor (|r| ~ 4e-16 at x = 1.41).
  std::vector<double> x{3.0}, r{7.0};
  for (int k = 1; k <= 8; ++k) {
    NewtonOptions capped = o;
    capped.max_iterations = k;
    Eigen::VectorXd xk = Eigen::VectorXd::Constant(1, 3.0);
    const NewtonSummary s = SolveAtFixedParameter(problem, 0.0, &xk, capped);
    x.push_back(xk[0]);
    r.push_back(xk[0] * xk[0] - 2.0);
    EXPECT_EQ(s.residual_norm, std::abs(r.back()));
    if (s.converged()) {
      EXPECT_EQ(s.iterations, k);
      break;
    }
    EXPECT_EQ(s.status, NewtonStatus::kNoConvergence);
  }
  // Converged in 6 iterations: r = 7, 1.36, 0.138, 2.2e-3, 6.2e-7, 4.8e-14, ~0.
  ASSERT_EQ(x.size(), 7u);
  // Newton's fixed point in floating point is within an ulp or two of sqrt(2) (ulp 2.2e-16).
  EXPECT_NEAR(x.back(), std::sqrt(2.0), 5e-16);
  for (std::size_t k = 0; k + 2 < r.size(); ++k) {
    // Exact identity for the full Newton step. Each x_{k+1} carries a rounding error of
    // ~3e-16, so r_{k+1} = x^2 - 2 is off by ~1e-15: 4e-15 (about 10 ulp of 2) bounds that.
    // For k = 0..3 this is a relative check of 1e-8 or better; a linearly convergent
    // iteration (r_{k+1} ~ c r_k) would miss it by orders of magnitude.
    EXPECT_NEAR(r[k + 1], r[k] * r[k] / (4.0 * x[k] * x[k]), 4e-15) << "k " << k;
  }
  // Without a line search the answer is the same (every full step decreases |r| here).
  o.line_search = false;
  Eigen::VectorXd xs = Eigen::VectorXd::Constant(1, 3.0);
  const NewtonSummary plain = SolveAtFixedParameter(problem, 0.0, &xs, o);
  EXPECT_TRUE(plain.converged());
  EXPECT_EQ(plain.iterations, 6);
}

// atan(x) = 0: the Newton map x - (1 + x^2) atan(x) overshoots for |x| > 1.3917 (the root of
// 2 x = (1 + x^2) atan x) and diverges from x0 = 2 (x1 = -3.54, x2 = 13.95, ...). Halving the
// step while |R| grows brings it into the basin.
TEST(Newton, LineSearchRescuesAnOvershootingStart) {
  const Arctangent problem;
  NewtonOptions o;
  o.line_search = false;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 2.0);
  const NewtonSummary full = SolveAtFixedParameter(problem, 0.0, &x, o);
  EXPECT_FALSE(full.converged()) << "x " << x[0];
  o.line_search = true;
  x.setConstant(2.0);
  const NewtonSummary damped = SolveAtFixedParameter(problem, 0.0, &x, o);
  ASSERT_TRUE(damped.converged()) << ToString(damped.status);
  // |atan x| ~ |x| near 0: converged to |R| < residual_tolerance means |x| < 1e-9.
  EXPECT_LT(std::abs(x[0]), o.residual_tolerance);
  EXPECT_LE(damped.residual_norm, o.residual_tolerance);
  // Near the root the full step is taken and convergence is cubic (atan'' = 0 at 0): a
  // handful of iterations after the first damped one.
  EXPECT_LE(damped.iterations, 7);
  if (Verbose()) {
    std::printf("atan: full Newton %s; line search %s in %d iterations, x = %.3g\n",
                ToString(full.status).c_str(), ToString(damped.status).c_str(), damped.iterations,
                x[0]);
  }
}


// Chord steps on x^2 = 2 + lambda down a grid of lambda: a factorisation handed from one
// solve to the next serves while its steps contract by chord_contraction, so most solves need
// no new Jacobian; each still meets the residual tolerance. A handed-over factorisation from a
// far-away point (slope 2 x at x = 10, five times the true one) does not contract and is
// replaced by a Newton step: the solve converges all the same. A contraction of 1 (no
// progress guaranteed) is rejected.
TEST(Newton, ChordStepsReuseAFactorisationAndRefreshWhenStale) {
  const SquareRoot problem;
  NewtonOptions o;
  o.chord_contraction = 0.25;
  Factorisation chord;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1.4);
  int factorisations = 0, solves = 0;
  for (double lambda = 0.0; lambda <= 1.0 + 1e-12; lambda += 0.05, ++solves) {
    const NewtonSummary s = SolveAtFixedParameter(problem, lambda, &x, o, &chord);
    ASSERT_TRUE(s.converged()) << "lambda " << lambda;
    EXPECT_LE(s.residual_norm, o.residual_tolerance);
    EXPECT_NEAR(x[0], std::sqrt(2.0 + lambda), 1e-9);
    EXPECT_LE(s.factorisations, s.iterations);
    factorisations += s.factorisations;
  }
  // The first solve factorises; a slope off by dlambda / (4 x^2) ~ 1 % per grid step keeps
  // contracting by far more than 4 for many steps.
  EXPECT_GE(factorisations, 1);
  EXPECT_LE(factorisations, solves / 4) << factorisations << " of " << solves;

  Eigen::MatrixXd far(1, 1);
  far(0, 0) = 20.0;
  chord.lu.compute(far);
  chord.valid = true;
  x.setConstant(1.5);
  const NewtonSummary stale = SolveAtFixedParameter(problem, 0.0, &x, o, &chord);
  ASSERT_TRUE(stale.converged());
  EXPECT_NEAR(x[0], std::sqrt(2.0), 1e-9);
  EXPECT_GE(stale.factorisations, 1);  // The stale one was replaced.

  o.chord_contraction = 1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lcokit::continuation
