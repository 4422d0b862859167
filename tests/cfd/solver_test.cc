// The steady flow solver: discrete properties (free-stream preservation, symmetry, determinism),
// inviscid lift against an independent panel method, laminar drag, beta independence, divergence
// detection. Coarse grids: each solve takes a second or two.
#include "lcokit/cfd/solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "lcokit/cfd/grid.h"
#include "lcokit/cfd/naca.h"
#include "lcokit/core/error.h"
#include "test_grids.h"

namespace lcokit::cfd {
namespace {

constexpr double kPi = 3.14159265358979323846;

StructuredGrid CoarseGrid(const std::string& code = "0012", int ni = 160, int nj = 32,
                          int airfoil = 112, double wall_spacing = 1e-3) {
  return testing::TestCGrid(code, ni, nj, airfoil, wall_spacing);
}

SolverOptions Options(TurbulenceModel model) {
  SolverOptions o;
  o.model = model;
  o.cfl_max = 50.0;
  o.max_iterations = 1500;
  return o;
}

// Hess-Smith panel method (constant-strength sources per panel and one vortex strength, Kutta
// condition of equal tangential speeds at the two trailing-edge panels; Moran, "An Introduction
// to Theoretical and Computational Aerodynamics", 1984, ch. 4), on the wall nodes of the grid,
// ordered clockwise from the lower trailing edge. Returns CL from the surface pressure.
double PanelMethodLift(const std::vector<Eigen::Vector2d>& nodes, double alpha) {
  const int n = static_cast<int>(nodes.size()) - 1;
  std::vector<double> th(n), xm(n), ym(n), len(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = nodes[i + 1] - nodes[i];
    th[i] = std::atan2(d.y(), d.x());
    len[i] = d.norm();
    xm[i] = 0.5 * (nodes[i].x() + nodes[i + 1].x());
    ym[i] = 0.5 * (nodes[i].y() + nodes[i + 1].y());
  }
  auto influence = [&](int i, int j, double* flog, double* ftan) {
    if (i == j) {
      *flog = 0.0;
      *ftan = kPi;
      return;
    }
    const double dxj = xm[i] - nodes[j].x(), dxjp = xm[i] - nodes[j + 1].x();
    const double dyj = ym[i] - nodes[j].y(), dyjp = ym[i] - nodes[j + 1].y();
    *flog = 0.5 * std::log((dxjp * dxjp + dyjp * dyjp) / (dxj * dxj + dyj * dyj));
    *ftan = std::atan2(dyjp * dxj - dxjp * dyj, dxjp * dxj + dyjp * dyj);
  };
  const double inv = 0.5 / kPi;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 1, n + 1);
  Eigen::VectorXd rhs(n + 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double flog, ftan;
      influence(i, j, &flog, &ftan);
      const double c = std::cos(th[i] - th[j]), s = std::sin(th[i] - th[j]);
      a(i, j) = inv * (ftan * c + flog * s);
      const double b = inv * (flog * c - ftan * s);
      a(i, n) += b;
      if (i == 0 || i == n - 1) {
        a(n, j) -= b;
        a(n, n) += a(i, j);
      }
    }
    rhs[i] = std::sin(th[i] - alpha);
  }
  rhs[n] = -std::cos(th[0] - alpha) - std::cos(th[n - 1] - alpha);
  const Eigen::VectorXd q = a.partialPivLu().solve(rhs);
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    double vt = std::cos(th[i] - alpha);
    for (int j = 0; j < n; ++j) {
      double flog, ftan;
      influence(i, j, &flog, &ftan);
      const double c = std::cos(th[i] - th[j]), s = std::sin(th[i] - th[j]);
      vt += -inv * q[j] * (flog * c - ftan * s) + q[n] * inv * (ftan * c + flog * s);
    }
    const double cp = 1.0 - vt * vt;
    const Eigen::Vector2d outward(-std::sin(th[i]), std::cos(th[i]));  // Clockwise ordering.
    force -= cp * outward * len[i];
  }
  return force.y() * std::cos(alpha) - force.x() * std::sin(alpha);
}

// The steady iterations' stall control (CflCeiling) on residual histories with a known
// character: watched from iteration 101 (after the ramp), the ceiling's floor 5 / 200.
constexpr int kStart = 101;
constexpr double kFloor = 5.0 / 200.0;

TEST(CflCeiling, ASlowSteadyDecreaseKeepsTheCeiling) {
  // 10 % per window of 100 (0.999^100 = 0.905): "stalled" by the 0.7 rule, but monotone. This is
  // how the angle change of a warm-started polar point decays on a fine grid; the old rule
  // halved the ceiling four times here and the point stopped converging.
  CflCeiling c(kStart, kFloor);
  double r = 1.0;
  for (int it = 1; it <= 3000; ++it, r *= 0.999) EXPECT_FALSE(c.Update(it, r)) << it;
  EXPECT_EQ(c.cuts(), 0);
  EXPECT_EQ(c.factor(), 1.0);
}

// A model of a CFL-limited iteration: each window's progress ratio (its smallest residual over
// the previous window's) is `ratio(factor)`, with the residual swinging by 30 % from one
// iteration to the next (an oscillating stall). Returns the iterations at which it was halved.
std::vector<int> Drive(CflCeiling* c, double (*ratio)(double factor), int iterations = 3000) {
  std::vector<int> cut_at;
  double r = 1.0;
  for (int it = 1; it <= iterations; ++it) {
    r *= std::pow(ratio(c->factor()), 0.01);
    if (c->Update(it, it % 2 == 0 ? r : 1.3 * r)) cut_at.push_back(it);
  }
  return cut_at;
}

TEST(CflCeiling, ACutThatEndsTheStallIsKept) {
  // Stuck at the full ceiling, converging (95 % per window) at half of it: what CFL 200 does
  // on NACA 0012 at 272 x 68, where one halving converges it.
  CflCeiling c(kStart, kFloor);
  const auto cut_at = Drive(&c, [](double f) { return f < 1.0 ? 0.05 : 1.0; });
  // The first window (101-200) has no previous window to stall against.
  EXPECT_EQ(cut_at, (std::vector<int>{300}));
  EXPECT_EQ(c.undone(), 0);
  EXPECT_EQ(c.factor(), 0.5);
}

TEST(CflCeiling, CutsThatEaseTheStallGoOnUntilItEnds) {
  CflCeiling c(kStart, kFloor);
  const auto cut_at = Drive(&c, [](double f) {
    return f == 1.0 ? 1.0 : f == 0.5 ? 0.85 : f == 0.25 ? 0.75 : 0.4;
  });
  EXPECT_EQ(cut_at, (std::vector<int>{300, 400, 500}));
  EXPECT_EQ(c.undone(), 0);
  EXPECT_EQ(c.factor(), 0.125);
}

TEST(CflCeiling, ACutThatDoesNotHelpIsUndoneForGood) {
  // A stall the CFL has nothing to do with (a residual at its floor; SST on the same grid rose
  // tenfold when the old rule cut it four times): one cut, judged useless a window later,
  // undone, and no more.
  CflCeiling c(kStart, kFloor);
  const auto cut_at = Drive(&c, [](double) { return 1.0; });
  EXPECT_EQ(cut_at, (std::vector<int>{300}));
  EXPECT_EQ(c.cuts(), 1);
  EXPECT_EQ(c.undone(), 1);
  EXPECT_EQ(c.factor(), 1.0);
}

TEST(CflCeiling, TheCeilingStopsAtItsFloor) {
  // Each cut eases the stall a little but never ends it: halvings down to the floor, 1 -> 1/64
  // (the first factor not above 5 / 200), then none.
  CflCeiling c(kStart, kFloor);
  const auto cut_at = Drive(&c, [](double f) { return 0.99 - 0.055 * std::log2(1.0 / f); });
  EXPECT_EQ(cut_at, (std::vector<int>{300, 400, 500, 600, 700, 800}));
  EXPECT_EQ(c.undone(), 0);
  EXPECT_DOUBLE_EQ(c.factor(), 1.0 / 64.0);
}

TEST(CflCeiling, KEpsilonsRuleHalvesEveryStallAndUndoesNothing) {
  // The rule before 2026-12-14, kept for k-eps: the slow steady decrease and the useless cut of
  // the tests above are both halved, window by window, down to the floor.
  for (bool oscillating : {false, true}) {
    CflCeiling c(kStart, kFloor, StallControl::kEveryStall);
    double r = 1.0;
    std::vector<int> cut_at;
    for (int it = 1; it <= 3000; ++it, r *= 0.999)
      if (c.Update(it, oscillating && it % 2 == 1 ? 1.3 * r : r)) cut_at.push_back(it);
    EXPECT_EQ(cut_at, (std::vector<int>{300, 400, 500, 600, 700, 800})) << oscillating;
    EXPECT_EQ(c.undone(), 0);
    EXPECT_DOUBLE_EQ(c.factor(), 1.0 / 64.0);
  }
}

TEST(CflCeiling, OffNeverMovesTheCeiling) {
  // The stall that the judged rule cuts at iteration 300 (ACutThatEndsTheStallIsKept).
  CflCeiling c(kStart, kFloor, StallControl::kOff);
  EXPECT_TRUE(Drive(&c, [](double f) { return f < 1.0 ? 0.05 : 1.0; }).empty());
  EXPECT_EQ(c.cuts(), 0);
  EXPECT_EQ(c.factor(), 1.0);
}

TEST(CflCeiling, AnOscillationThatConvergesAndTheRampAreLeftAlone) {
  CflCeiling c(kStart, kFloor);
  double r = 1.0;
  for (int it = 1; it <= 3000; ++it, r *= 0.97) {
    // Flat and oscillating before the start (the ramp), then falling 95 % per window while it
    // oscillates by 30 %.
    const double total = it < kStart ? (it % 2 == 0 ? 1.0 : 2.0) : r * (it % 2 == 0 ? 1.0 : 1.3);
    EXPECT_FALSE(c.Update(it, total)) << it;
  }
  EXPECT_EQ(c.cuts(), 0);
}

TEST(StallControl, NamesRoundTripAndAutoFollowsWhatEachModelNeeds) {
  for (StallControl c : {StallControl::kAuto, StallControl::kJudged, StallControl::kEveryStall,
                         StallControl::kOff})
    EXPECT_EQ(ParseStallControl(ToString(c)), c);
  try {
    ParseStallControl("never", "case.toml:cfd.stall_control");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "case.toml:cfd.stall_control");
    EXPECT_NE(std::string(e.what()).find("'never'"), std::string::npos) << e.what();
  }
  // Measured (CflCeiling's comment): Euler's cold starts on fine grids need no control, k-eps's
  // steady iterations need the cascade, and the judged rule serves the others.
  EXPECT_EQ(ResolveStallControl(StallControl::kAuto, TurbulenceModel::kEuler), StallControl::kOff);
  EXPECT_EQ(ResolveStallControl(StallControl::kAuto, TurbulenceModel::kKEpsilon),
            StallControl::kEveryStall);
  for (TurbulenceModel m : {TurbulenceModel::kLaminar, TurbulenceModel::kSpalartAllmaras,
                            TurbulenceModel::kSst})
    EXPECT_EQ(ResolveStallControl(StallControl::kAuto, m), StallControl::kJudged);
  // A choice that is not auto is the user's, for every model.
  EXPECT_EQ(ResolveStallControl(StallControl::kJudged, TurbulenceModel::kEuler),
            StallControl::kJudged);
  EXPECT_EQ(ResolveStallControl(StallControl::kOff, TurbulenceModel::kKEpsilon), StallControl::kOff);
}

TEST(FlowSolver, UniformFlowHasZeroResidualAwayFromTheWall) {
  // Closed cells and the wake-cut ghosts: a uniform state is an exact discrete solution wherever
  // the wall does not enter the stencil (every cell of the wake columns, and j >= 2).
  const StructuredGrid grid = CoarseGrid();
  FlowConditions fc;
  fc.alpha_deg = 7.0;
  SolverOptions o = Options(TurbulenceModel::kEuler);
  o.point_vortex = false;
  FlowSolver solver(grid, 1.0, fc, o);
  EXPECT_LT(testing::MaxResidualAwayFromTheWall(solver), 1e-10);
  // ... and not where the wall is: the test can fail.
  EXPECT_GT(solver.Residual().row(grid.ni() / 2).norm(), 1e-4);
}

TEST(FlowSolver, SymmetricSectionAtZeroIncidenceHasNoLiftAndNearlyNoInviscidDrag) {
  FlowSolver solver(CoarseGrid(), 1.0, {}, Options(TurbulenceModel::kEuler));
  const SteadySummary s = solver.SolveSteady();
  ASSERT_EQ(s.status, SteadySummary::Status::kConverged) << s.message;
  EXPECT_NEAR(s.loads.cl, 0.0, 1e-6);
  EXPECT_NEAR(s.loads.cm, 0.0, 1e-6);
  // d'Alembert: no drag in potential flow; the numerical drag of the limited scheme on this
  // coarse grid stays small.
  EXPECT_GT(s.loads.cd, -1e-3);
  EXPECT_LT(s.loads.cd, 4e-3);
  EXPECT_EQ(s.loads.cd_friction, 0.0);
}

TEST(FlowSolver, AConvergedStateRestartedIsConvergedOnceTheLoadWindowHasPassed) {
  // A warm start measures its residual drop from the reference of the solve it came from: a
  // converged state handed to a new solver at the same angle is converged as soon as the loads
  // have been watched for the load window. Measured from its own first residuals (before
  // 2026-12-14) the drop of 1e-6 asked for a residual far below the converged one, and this
  // solve ran to max_iterations.
  const StructuredGrid grid = CoarseGrid();
  FlowConditions fc;
  fc.alpha_deg = 4.0;
  const SolverOptions o = Options(TurbulenceModel::kEuler);
  FlowSolver cold(grid, 1.0, fc, o);
  const SteadySummary a = cold.SolveSteady();
  ASSERT_EQ(a.status, SteadySummary::Status::kConverged) << a.message;
  FlowSolver warm(grid, 1.0, fc, o);
  warm.CopyStateFrom(cold);
  const SteadySummary b = warm.SolveSteady();
  ASSERT_EQ(b.status, SteadySummary::Status::kConverged) << b.message;
  EXPECT_EQ(b.iterations, o.load_window + 1);
  EXPECT_NEAR(b.loads.cl, a.loads.cl, 1e-5);
  EXPECT_LT(b.residual_drop, o.residual_drop);
}

TEST(FlowSolver, InviscidLiftMatchesAPanelMethod) {
  // NACA 0012 at 4 deg: Euler with the unlimited kappa = 1/3 scheme against Hess-Smith on the
  // same wall nodes. The difference on this 160 x 32 grid is the truncation error of both plus
  // the 10-chord far field with its point vortex.
  const StructuredGrid grid = CoarseGrid();
  std::vector<Eigen::Vector2d> wall;
  for (int i = grid.trailing_edge_lower(); i <= grid.trailing_edge_upper(); ++i)
    wall.push_back(grid.node(i, 0));
  const double alpha = 4.0;
  const double cl_panel = PanelMethodLift(wall, alpha * kPi / 180.0);
  // The panel method itself: thickness raises the slope above 2 pi (about 2 pi (1 + 0.77 t/c)).
  EXPECT_GT(cl_panel, 2.0 * kPi * alpha * kPi / 180.0);
  EXPECT_LT(cl_panel, 2.0 * kPi * 1.12 * alpha * kPi / 180.0);

  FlowConditions fc;
  fc.alpha_deg = alpha;
  SolverOptions o = Options(TurbulenceModel::kEuler);
  o.muscl.limiter = Limiter::kNone;
  FlowSolver solver(grid, 1.0, fc, o);
  const SteadySummary s = solver.SolveSteady();
  ASSERT_EQ(s.status, SteadySummary::Status::kConverged) << s.message;
  std::printf("NACA 0012, 4 deg: CL Euler %.5f, panel %.5f (%d iterations)\n", s.loads.cl, cl_panel,
              s.iterations);
  EXPECT_NEAR(s.loads.cl / cl_panel, 1.0, 0.015) << s.loads.cl << " vs " << cl_panel;
  // Quarter-chord moment of a symmetric section in potential flow: near zero.
  EXPECT_NEAR(s.loads.cm, 0.0, 0.01);
  // Moments about two points differ by the lever arm of the force.
  const Loads le = solver.ComputeLoads({0.0, 0.0});
  EXPECT_NEAR(le.cm - s.loads.cm, -0.25 * s.loads.cy, 1e-12);
}

TEST(FlowSolver, SteadyInviscidLiftDoesNotDependOnTheArtificialCompressibility) {
  // beta enters the converged state only through the scaling of the Roe dissipation.
  const StructuredGrid grid = CoarseGrid();
  FlowConditions fc;
  fc.alpha_deg = 4.0;
  std::vector<double> cl;
  for (double beta : {2.0, 5.0, 10.0}) {
    SolverOptions o = Options(TurbulenceModel::kEuler);
    o.beta = beta;
    FlowSolver solver(grid, 1.0, fc, o);
    const SteadySummary s = solver.SolveSteady();
    ASSERT_EQ(s.status, SteadySummary::Status::kConverged) << beta << ": " << s.message;
    cl.push_back(s.loads.cl);
  }
  std::printf("CL at beta 2, 5, 10: %.5f %.5f %.5f\n", cl[0], cl[1], cl[2]);
  EXPECT_NEAR(cl[0] / cl[1], 1.0, 0.01);
  EXPECT_NEAR(cl[2] / cl[1], 1.0, 0.01);
}

TEST(FlowSolver, LaminarDragOfNaca0012AtReynolds5000) {
  // A standard laminar case (e.g. Swanson & Langer, Computers & Fluids 2016, with compressible
  // codes at M 0.5: CD = 0.0555; incompressible results cluster at 0.053-0.056), friction about
  // 60 % of it. This coarse grid (160 x 48) may differ from the grid-converged value by a few
  // per cent.
  FlowConditions fc;
  fc.reynolds = 5000.0;
  FlowSolver solver(CoarseGrid("0012", 160, 48), 1.0, fc, Options(TurbulenceModel::kLaminar));
  const SteadySummary s = solver.SolveSteady();
  ASSERT_EQ(s.status, SteadySummary::Status::kConverged) << s.message;
  std::printf("NACA 0012, Re 5000: CD %.5f (friction %.5f), %d iterations\n", s.loads.cd,
              s.loads.cd_friction, s.iterations);
  EXPECT_NEAR(s.loads.cd, 0.0545, 0.003);
  EXPECT_NEAR(s.loads.cd_friction / s.loads.cd, 0.62, 0.05);
  EXPECT_NEAR(s.loads.cl, 0.0, 1e-6);
  // Skin friction positive (attached, towards +x) over the front half of both sides.
  const WallDistribution w = solver.ComputeWallDistribution();
  for (size_t k = 0; k < w.x.size(); ++k) {
    if (w.x[k] > 0.02 && w.x[k] < 0.5) {
      EXPECT_GT(w.cf[k], 0.0) << w.x[k];
    }
  }
}

TEST(FlowSolver, TwoThreadsGiveBitIdenticalIterates) {
  // 5120 cells: above the size below which the solver runs on one thread anyway.
  const StructuredGrid grid = CoarseGrid("0015", 160, 32, 112, 2e-3);
  FlowConditions fc;
  fc.alpha_deg = 3.0;
  fc.reynolds = 1e5;
  SolverOptions o = Options(TurbulenceModel::kSpalartAllmaras);
  std::vector<IterationRecord> r[2];
  for (int t = 1; t <= 2; ++t) {
    o.threads = t;
    FlowSolver solver(grid, 1.0, fc, o);
    for (int k = 0; k < 20; ++k) r[t - 1].push_back(solver.Iterate(5.0));
  }
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(r[0][k].residual, r[1][k].residual) << k;
    EXPECT_EQ(r[0][k].cl, r[1][k].cl) << k;
  }
}

TEST(FlowSolver, DivergenceIsReportedWithIterationAndCell) {
  const StructuredGrid grid = CoarseGrid("0012", 96, 24, 64, 2e-3);
  FlowSolver solver(grid, 1.0, {}, Options(TurbulenceModel::kEuler));
  solver.SetState(40, 3, {std::numeric_limits<double>::quiet_NaN(), 1.0, 0.0});
  const SteadySummary s = solver.SolveSteady();
  EXPECT_EQ(s.status, SteadySummary::Status::kDiverged);
  EXPECT_EQ(s.iterations, 1);
  EXPECT_NE(s.message.find("iteration 1"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("cell ("), std::string::npos) << s.message;
}

TEST(FlowSolver, RejectsBadOptions) {
  const StructuredGrid grid = CoarseGrid("0012", 96, 24, 64, 2e-3);
  SolverOptions o;
  o.beta = -1.0;
  EXPECT_THROW(FlowSolver(grid, 1.0, {}, o), InputError);
  o = SolverOptions();
  o.cfl_max = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FlowSolver(grid, 1.0, {}, o), InputError);
  FlowConditions fc;
  fc.reynolds = 0.0;
  EXPECT_THROW(FlowSolver(grid, 1.0, fc, SolverOptions()), InputError);
}

}  // namespace
}  // namespace lcokit::cfd
