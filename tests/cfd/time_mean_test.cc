// The time-accurate polar point (time_mean.h): the statistics and the frequency of planted
// signals, and a steady flow marched in time staying the steady solution.
#include "lcokit/cfd/time_mean.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "lcokit/core/error.h"
#include "test_grids.h"

namespace lcokit::cfd {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(TimeMean, StatisticsOfASineWithADriftingMean) {
  // x = 1 + 0.01 t + 0.3 sin(2 pi t), 600 samples at dt 0.05 (30 whole periods, 15 per half):
  // the sine averages out of the mean and of each half, which the drift alone separates by
  // 0.01 * 15; min at the first trough (t = 0.75), max at the last crest (t = 29.25).
  const double dt = 0.05;
  std::vector<double> x, sine;
  for (int k = 0; k < 600; ++k) {
    const double t = k * dt;
    sine.push_back(0.3 * std::sin(2.0 * kPi * t));
    x.push_back(1.0 + 0.01 * t + sine.back());
  }
  const SampleStatistics s = ComputeSampleStatistics(x);
  EXPECT_NEAR(s.mean, 1.0 + 0.01 * 0.5 * 599 * dt, 1e-12);
  EXPECT_NEAR(s.first_half_mean, 1.0 + 0.01 * 0.5 * 299 * dt, 1e-12);
  EXPECT_NEAR(s.second_half_mean, 1.0 + 0.01 * (15.0 + 0.5 * 299 * dt), 1e-12);
  EXPECT_NEAR(s.half_difference(), 0.15, 1e-12);
  EXPECT_NEAR(s.min, 1.0 + 0.0075 - 0.3, 1e-12);
  EXPECT_NEAR(s.max, 1.0 + 0.2925 + 0.3, 1e-12);
  // rms about the mean: of a sampled sine over whole periods exactly amplitude / sqrt(2).
  EXPECT_NEAR(ComputeSampleStatistics(sine).rms, 0.3 / std::sqrt(2.0), 1e-12);
}

TEST(TimeMean, HalfMeansOverWholePeriodsRemoveThePartialPeriodBias) {
  // 0.3 sin(2 pi t / 2.7) over 29.7 units at dt 0.05 (594 samples, 5.5 periods per half): the
  // plain halves end on a positive and on a negative half lobe and differ by about
  // 2 x 0.3 / (5.5 pi) = 0.035; the whole-period halves (5 periods of 54 samples, from the
  // start and from the end) by round-off.
  const double dt = 0.05, period = 2.7;
  std::vector<double> x;
  for (int k = 0; k < 594; ++k) x.push_back(0.3 * std::sin(2.0 * kPi * k * dt / period));
  const SampleStatistics plain = ComputeSampleStatistics(x);
  const SampleStatistics whole = ComputeSampleStatistics(x, period / dt);
  EXPECT_NEAR(plain.half_difference(), -2.0 * 0.3 / (5.5 * kPi), 2e-3);
  EXPECT_LT(std::abs(whole.half_difference()), 1e-12);
  EXPECT_EQ(plain.mean, whole.mean);
  EXPECT_EQ(plain.rms, whole.rms);
}

TEST(TimeMean, DominantFrequencyOfAPlantedSheddingSignalWithNoiseAndDrift) {
  // A shedding-like CL: 0.613 cycles per unit with a harmonic, a drift and noise (seeded), 30
  // units at dt 0.05. The drift would dominate the lowest bins without the trend removal.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  const double f = 0.613, dt = 0.05;
  std::vector<double> x;
  for (int k = 0; k < 600; ++k) {
    const double t = k * dt;
    x.push_back(0.9 - 0.01 * t + 0.15 * std::sin(2.0 * kPi * f * t + 0.4) +
                0.05 * std::sin(4.0 * kPi * f * t) + noise(rng));
  }
  // Padded bin spacing 1 / (16384 dt) = 0.0012; the window's resolution is 1/30 = 0.033.
  EXPECT_NEAR(DominantFrequency(x, dt), f, 0.002);
  // Time units scale the answer.
  EXPECT_NEAR(DominantFrequency(x, 2.0 * dt), f / 2.0, 0.001);
  // No fluctuation, or a pure line: no frequency.
  EXPECT_EQ(DominantFrequency(std::vector<double>(600, 0.7), dt), 0.0);
  std::vector<double> line;
  for (int k = 0; k < 600; ++k) line.push_back(0.1 + 1e-3 * k);
  EXPECT_EQ(DominantFrequency(line, dt), 0.0);
}

TEST(TimeMean, OptionsNameTheirCaseKey) {
  TimeMeanOptions o;
  EXPECT_NO_THROW(o.Validate());
  auto where = [](const TimeMeanOptions& bad) {
    try {
      bad.Validate();
    } catch (const InputError& e) {
      return e.where();
    }
    return std::string("(accepted)");
  };
  TimeMeanOptions a = o;
  a.time = -1.0;
  EXPECT_EQ(where(a), "cfd.unsteady_time");
  a = o;
  a.dt = 0.0;
  EXPECT_EQ(where(a), "cfd.unsteady_time_step");
  a = o;
  a.transient = 39.5;  // 10 steps left.
  EXPECT_EQ(where(a), "cfd.unsteady_transient");
  a = o;
  a.settle_tolerance = 0.0;
  EXPECT_EQ(where(a), "cfd.unsteady_settle_tolerance");
  a = o;
  a.inner_drop = 1.5;
  EXPECT_EQ(where(a), "cfd.inner_drop");
}

TEST(TimeMean, ASteadyFlowMarchedInTimeStaysTheSteadySolution) {
  // Euler at 3 deg on a coarse grid, converged steadily; marched 4 c/U in time from it (the
  // far-field vortex kept, as the polar does), the loads must stay the steady ones: the steady
  // state is a fixed point of the dual-time iteration, and the time mean of a flow without
  // shedding is that state. Inner drop 1e-3 so that the inner error (1e-1 of each step's
  // initial residual, itself round-off here) is not what is measured.
  const StructuredGrid grid = testing::TestCGrid("0015", 96, 24, 64, 2e-3);
  FlowConditions fc;
  fc.alpha_deg = 3.0;
  SolverOptions so;
  so.model = TurbulenceModel::kEuler;
  so.threads = 1;
  FlowSolver solver(grid, 1.0, fc, so);
  const SteadySummary steady = solver.SolveSteady();
  ASSERT_EQ(steady.status, SteadySummary::Status::kConverged) << steady.message;
  TimeMeanOptions o;
  o.time = 4.0;
  o.transient = 1.0;
  o.dt = 0.1;
  o.inner_drop = 1e-3;
  const TimeMeanSummary s = SolveTimeMean(solver, o);
  ASSERT_EQ(s.status, TimeMeanSummary::Status::kSettled) << s.message;
  EXPECT_EQ(s.steps, 40);
  EXPECT_EQ(s.samples, 30);
  EXPECT_NEAR(s.window, 3.0, 1e-12);
  // Converged steadily to a residual drop 1e-6 and CL steady to 1e-5 over 50 iterations.
  EXPECT_NEAR(s.cl.mean, steady.loads.cl, 1e-4);
  EXPECT_NEAR(s.cd.mean, steady.loads.cd, 1e-4);
  EXPECT_NEAR(s.cm.mean, steady.loads.cm, 1e-4);
  EXPECT_LT(s.cl.max - s.cl.min, 1e-4);
  EXPECT_EQ(s.mean.cl, s.cl.mean);
}

}  // namespace
}  // namespace lcokit::cfd
