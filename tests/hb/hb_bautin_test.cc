// A subcritical Hopf bifurcation with a known branch of cycles: the Bautin normal form in
// Cartesian coordinates,
//   x' = lambda x - y + x (r^2 - r^4),   y' = x + lambda y + y (r^2 - r^4),   r^2 = x^2 + y^2,
// i.e. r' = r (lambda + r^2 - r^4), theta' = 1 (Kuznetsov, "Elements of Applied Bifurcation
// Theory", Sec. 8.3). The equilibrium 0 has the eigenvalues lambda +- i: a Hopf point at
// lambda = 0 with omega = 1, subcritical because the cubic coefficient is +1. The cycles are the
// circles r^2 = (1 -+ sqrt(1 + 4 lambda)) / 2, with omega = 1 exactly, for -1/4 < lambda (inner
// one only for lambda < 0): the inner family born at the Hopf point turns at the fold lambda =
// -1/4, r = 1/sqrt(2), into the outer family. The radial Floquet exponent is d(r')/dr on the
// cycle, 2 r^2 - 4 r^4, so the non-trivial multiplier is exp(2 pi (2 r^2 - 4 r^4)): the inner
// cycles (r^2 < 1/2) are unstable, the outer ones stable.
//
// The cycles are single circles x = r cos tau, y = r sin tau: harmonic balance with any H >= 1
// and N >= (5 + 1) H + 1 samples (exact AFT for the quintic) represents them without truncation
// error, so the checks below are at the Newton tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "lcokit/hb/branch.h"
#include "lcokit/hb/harmonic_balance.h"

namespace lcokit {
namespace {

bool Verbose() { return std::getenv("LCOKIT_VERBOSE") != nullptr; }

class Bautin final : public ParametricSystem {
 public:
  int size() const override { return 2; }
  EvalStatus Rhs(const double* s, double lambda, double* f) const override {
    const double x = s[0], y = s[1], r2 = x * x + y * y, g = r2 - r2 * r2;
    f[0] = lambda * x - y + x * g;
    f[1] = x + lambda * y + y * g;
    return EvalStatus::kOk;
  }
  EvalStatus Jacobian(const double* s, double lambda, Eigen::MatrixXd* dfdy,
                      Eigen::VectorXd* dfdl) const override {
    const double x = s[0], y = s[1], r2 = x * x + y * y, g = r2 - r2 * r2;
    const double gx = 2.0 * x * (1.0 - 2.0 * r2), gy = 2.0 * y * (1.0 - 2.0 * r2);  // dg/dx, dg/dy
    dfdy->resize(2, 2);
    *dfdy << lambda + g + x * gx, -1.0 + x * gy, 1.0 + y * gx, lambda + g + y * gy;
    if (dfdl != nullptr) *dfdl = Eigen::Vector2d(x, y);
    return EvalStatus::kOk;
  }
  std::string parameter_name() const override { return "lambda"; }
};

// Radius of the cycle at lambda: inner (r^2 < 1/2) or outer branch.
double CycleRadius(double lambda, bool inner) {
  const double d = std::sqrt(1.0 + 4.0 * lambda);
  return std::sqrt(0.5 * (inner ? 1.0 - d : 1.0 + d));
}

// Analytic non-trivial Floquet multiplier of the cycle of radius r.
double RadialMultiplier(double r) {
  const double r2 = r * r;
  return std::exp(2.0 * M_PI * (2.0 * r2 - 4.0 * r2 * r2));
}

// The model's analytic Jacobian against central differences (a wrong model would make every
// test below meaningless).
TEST(HbBautin, ModelJacobianIsExact) {
  const Bautin s;
  const double y[2] = {0.7, -0.4}, lambda = -0.1, h = 1e-6;
  Eigen::MatrixXd j;
  Eigen::VectorXd jl;
  ASSERT_EQ(s.Jacobian(y, lambda, &j, &jl), EvalStatus::kOk);
  for (int c = 0; c <= 2; ++c) {
    double yp[2] = {y[0], y[1]}, ym[2] = {y[0], y[1]}, lp = lambda, lm = lambda;
    if (c < 2) {
      yp[c] += h;
      ym[c] -= h;
    } else {
      lp += h;
      lm -= h;
    }
    Eigen::Vector2d fp, fm;
    s.Rhs(yp, lp, fp.data());
    s.Rhs(ym, lm, fm.data());
    const Eigen::Vector2d fd = (fp - fm) / (2.0 * h);
    const Eigen::Vector2d exact = c < 2 ? Eigen::Vector2d(j.col(c)) : Eigen::Vector2d(jl);
    // Central differences with h = 1e-6 on O(1) quintic terms: truncation ~ h^2 * f''' ~ 1e-11,
    // rounding ~ 1e-16 / h = 1e-10.
    EXPECT_LT((fd - exact).cwiseAbs().maxCoeff(), 1e-9) << "column " << c;
  }
}

TEST(HbBautin, SubcriticalHopfAndTheFoldOfCycles) {
  const Bautin system;
  hb::BranchOptions bo;
  bo.lambda_min = -0.5;
  bo.lambda_max = 0.5;
  bo.harmonics = 3;
  bo.phase_state = 0;
  bo.nonlinearity_degree = 5;
  bo.continuation.max_step = 0.05;  // Arclength; the whole branch is ~2.6 long.
  // The harmonic-balance residual of a cycle of radius r is r (lambda + r^2 - r^4) in the
  // x_c1 equation: at the default absolute tolerance (1e-9) a cycle of radius 0.035 is only
  // located to ~1e-9 / r = 3e-8 in lambda (measured 1.4e-8). The checks below are against
  // exact values, so the corrector runs to 1e-12 (rounding of the residual is ~1e-16).
  const double tol = 1e-12;
  bo.continuation.newton.residual_tolerance = tol;
  // Plain Newton: the aliasing check below re-evaluates the residual at 2N relative to the
  // cycle's size, and isolates the AFT's exactness only if the solutions' own residual is far
  // below tol, as Newton's quadratic last step leaves it (chord steps stop just below tol).
  bo.continuation.newton.chord_contraction = 0.0;

  // Equilibria: 0 throughout, stable for lambda < 0; one Hopf point at lambda = 0, omega = 1.
  const hb::EquilibriumBranch eq = hb::FollowEquilibria(system, Eigen::Vector2d::Zero(), bo);
  ASSERT_FALSE(eq.points.empty());
  for (const auto& p : eq.points) {
    EXPECT_EQ(p.y.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_NEAR(p.max_real_part, p.lambda, 1e-14);
    if (p.lambda != 0.0) {
      EXPECT_EQ(p.stable, p.lambda < 0.0) << p.lambda;
    }
  }
  ASSERT_EQ(eq.hopf.size(), 1u);
  const hb::HopfPoint& hopf = eq.hopf[0];
  EXPECT_TRUE(hopf.located);
  // The real part is exactly lambda: secant iterations land on 0 up to rounding (1e-10 is the
  // required accuracy; rounding of the secant formula is ~1e-17).
  EXPECT_NEAR(hopf.lambda, 0.0, 1e-10);
  EXPECT_NEAR(hopf.omega, 1.0, 1e-12);  // Eigenvalue imag part, rounding ~1e-16.
  ASSERT_EQ(hopf.eigenvector.size(), 2);
  // The eigenvector of +i is (1, -i) up to a complex factor.
  EXPECT_NEAR(std::abs(hopf.eigenvector[1] / hopf.eigenvector[0] - std::complex<double>(0, -1)),
              0.0, 1e-12);

  const hb::CycleBranch branch = hb::FollowCyclesFromHopf(system, hopf, bo);
  ASSERT_TRUE(branch.ok) << branch.messages.back();
  ASSERT_GE(branch.points.size(), 20u);
  EXPECT_EQ(branch.harmonics, 3);
  // N from the aliasing rule: 6 H + 1 = 19 -> at least 32, and the AFT of the quintic is
  // exact: re-evaluated at 2N the residual is that of the solution, below the tolerance.
  EXPECT_EQ(branch.time_samples, 32);
  EXPECT_LE(branch.max_aliasing_residual, tol);

  // Along the branch: the circle of the formula, omega = 1, Floquet multipliers.
  double max_radius_error = 0.0, max_equation_error = 0.0, max_omega_error = 0.0,
         max_multiplier_error = 0.0, max_lambda = -1.0;
  int inner = 0, outer = 0, compared = 0;
  for (std::size_t i = 1; i < branch.points.size(); ++i) {  // Point 0 is the Hopf point.
    const hb::CyclePoint& p = branch.points[i];
    const double r = p.amplitude[0], lambda = p.lambda;
    max_lambda = std::max(max_lambda, lambda);
    // Circles: x and y have the same amplitude, zero mean and no higher harmonics.
    EXPECT_NEAR(p.amplitude[1], r, 1e-12);
    EXPECT_NEAR(p.mean[0], 0.0, 1e-12);
    EXPECT_LT(p.harmonic.rightCols(2).maxCoeff(), 1e-12);
    // The branch equation lambda + r^2 - r^4 = 0: its residual is the harmonic-balance
    // residual divided by r (see above), so below tol / r; 2 tol / r allows for the residual
    // being shared between the x_c1 and y_s1 equations.
    const double equation = lambda + r * r - r * r * r * r;
    max_equation_error = std::max(max_equation_error, std::abs(equation));
    EXPECT_LE(std::abs(equation), 2.0 * tol / r) << "lambda " << lambda << " r " << r;
    // The explicit formula r(lambda): an error e in the branch equation moves r by
    // e dr/dlambda = e / (2 r sqrt(1 + 4 lambda)), which blows up at the Hopf point (r -> 0)
    // and at the fold (1 + 4 lambda -> 0). Compared to 1e-8 wherever that bound, with
    // e = 2 tol / r, is below 1e-9 (all but the points closest to those two).
    const bool is_inner = r * r < 0.5;
    const double radius_bound =
        2.0 * tol / r / (2.0 * r * std::sqrt(std::max(0.0, 1.0 + 4.0 * lambda)));
    if (radius_bound < 1e-9) {
      const double err = r - CycleRadius(lambda, is_inner);
      max_radius_error = std::max(max_radius_error, std::abs(err));
      EXPECT_NEAR(err, 0.0, 1e-8) << "lambda " << lambda << (is_inner ? " inner" : " outer");
      ++compared;
    }
    // omega = 1: the frequency equation is scaled by the amplitude, so its accuracy is the
    // Newton tolerance / r; 1e-9 covers r >= 1e-3 at the tolerance and smaller r at the
    // quadratic convergence actually reached.
    max_omega_error = std::max(max_omega_error, std::abs(p.omega - 1.0));
    EXPECT_NEAR(p.omega, 1.0, 1e-9) << "lambda " << lambda;
    // Floquet: the trivial multiplier is 1, the other exp(2 pi (2 r^2 - 4 r^4)). Hill's
    // method is exact here (the Floquet vectors are single harmonics); the eigenvalues of the
    // 14 x 14 Hill matrix are accurate to ~1e-14, and the radius to ~1e-10: 1e-8 relative.
    const hb::Floquet& f = p.floquet;
    ASSERT_EQ(f.multipliers.size(), 2);
    ASSERT_GE(f.trivial, 0);
    const std::complex<double> mu = f.multipliers[1 - f.trivial];
    const double expected = RadialMultiplier(r);
    EXPECT_NEAR(std::abs(f.multipliers[f.trivial] - 1.0), 0.0, 1e-8);
    EXPECT_NEAR(mu.real() / expected, 1.0, 1e-8) << "lambda " << lambda;
    EXPECT_NEAR(mu.imag(), 0.0, 1e-8);
    max_multiplier_error = std::max(max_multiplier_error, std::abs(mu.real() / expected - 1.0));
    // Stability: where the multiplier is clear of the stability tolerance (1e-6) by a factor
    // of 10, inner cycles are unstable and outer ones stable.
    if (std::abs(expected - 1.0) > 1e-5) {
      EXPECT_EQ(f.stable, !is_inner) << "lambda " << lambda << " r " << r;
      (is_inner ? inner : outer)++;
    }
  }
  EXPECT_GE(inner, 5);
  EXPECT_GE(outer, 5);
  // All but the handful of points next to the Hopf point and the fold (8 of 50 here).
  EXPECT_GE(compared, static_cast<int>(branch.points.size()) - 12);
  // The branch was followed through the fold to the end of the range.
  EXPECT_GT(max_lambda, 0.45);

  // Special points: the Hopf point, and one fold, located at lambda = -1/4, r = 1/sqrt(2).
  // Nothing else happens on this branch: the only stability change is at that fold.
  std::vector<hb::SpecialPoint> folds;
  std::string listing;
  int hopfs = 0;
  for (const auto& sp : branch.special) {
    listing += " " + sp.type + "@" + std::to_string(sp.lambda) + (sp.located ? "" : "(bracketed)");
    if (sp.type == "hopf") {
      ++hopfs;
      EXPECT_NEAR(sp.lambda, 0.0, 1e-10);
      EXPECT_NEAR(sp.frequency_hz, 1.0 / (2.0 * M_PI), 1e-12);
    } else if (sp.type == "fold") {
      folds.push_back(sp);
    } else {
      ADD_FAILURE() << "unexpected special point " << sp.type << " at lambda " << sp.lambda;
    }
  }
  EXPECT_EQ(hopfs, 1);
  EXPECT_EQ(folds.size(), 1u) << "special points:" << listing;
  const auto fold = std::min_element(folds.begin(), folds.end(), [](const auto& a, const auto& b) {
    return std::abs(a.lambda + 0.25) < std::abs(b.lambda + 0.25);
  });
  ASSERT_NE(fold, folds.end());
  EXPECT_TRUE(fold->located);
  // Located where the tangent's lambda component is < 1e-8. With ds^2 = 2 dr^2 + dlambda^2
  // (r enters twice, as x_c1 and y_s1) and lambda = r^4 - r^2, that component is
  // ~ 4 (r - r*) / sqrt(2): |r - r*| < 4e-9 and |lambda + 1/4| ~ 2 (r - r*)^2 < 1e-16.
  EXPECT_NEAR(fold->lambda, -0.25, 1e-10);
  EXPECT_NEAR(fold->amplitude, 1.0 / std::sqrt(2.0), 1e-8);
  EXPECT_NEAR(fold->frequency_hz, 1.0 / (2.0 * M_PI), 1e-10);
  if (Verbose()) {
    std::printf(
        "hopf lambda %.3g omega-1 %.3g; %zu points (%d inner, %d outer, %d compared); "
        "max errors: radius %.3g, branch equation %.3g, omega %.3g, multiplier %.3g; "
        "fold lambda+1/4 %.3g, r-1/sqrt2 %.3g; special:%s\n",
        hopf.lambda, hopf.omega - 1.0, branch.points.size(), inner, outer, compared,
        max_radius_error, max_equation_error, max_omega_error, max_multiplier_error,
        fold->lambda + 0.25, fold->amplitude - 1.0 / std::sqrt(2.0), listing.c_str());
    for (const auto& m : branch.messages) std::printf("  %s\n", m.c_str());
  }
}

}  // namespace
}  // namespace lcokit
