// The sweep library: the Monte Carlo design, the distributions, each point's inputs, the spec's
// checks, the store (written once, refused for another spec) and the runner (threads: results
// independent of the number of jobs; resume computes only what is missing; failures recorded).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "lcokit/core/error.h"
#include "lcokit/hb/bifurcation_study.h"
#include "lcokit/sweep/analysis.h"
#include "lcokit/sweep/spec.h"
#include "lcokit/sweep/store.h"
#include "lcokit/sweep/sweep.h"

namespace lcokit::sweep {
namespace {

namespace fs = std::filesystem;

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "lcokit_sweep_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    tmp_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(tmp_, ignored);
  }
  fs::path Write(const std::string& name, const std::string& text) const {
    std::ofstream(tmp_ / name) << text;
    return tmp_ / name;
  }
  static std::string Case() { return std::string("case = \"") + LCOKIT_SOURCE_DIR + "/models/nata.toml\"\n"; }
  // A simulate sweep of short quasi-steady releases (tens of milliseconds a point).
  fs::path SimulateSpec(const std::string& name, const std::string& factors, int samples = 0) const {
    return Write(name, "[sweep]\n" + Case() + "analysis = \"simulate\"\nsamples = " + std::to_string(samples) +
                           "\nseed = 3\n[analysis]\naero = \"quasi-steady\"\nvelocity = 18.0\nalpha0 = 0.2\nh0 = 0.0\n"
                           "t-end = 6.0\n" + factors);
  }
  // The spec's complaint, or "" if it reads.
  std::string Complaint(const std::string& text) const {
    try {
      ReadSweepSpec(Write("bad.toml", text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path tmp_;
};

SweepOptions Jobs(int n) {
  SweepOptions o;
  o.jobs = n;
  return o;
}

// The rows' results (not their timings), for comparing two runs.
std::vector<std::string> Results(const SweepStore& store) {
  std::vector<std::string> out;
  for (const PointRow& r : store.Rows())
    out.push_back(std::to_string(r.index) + " " + ToString(r.status) + " " + r.inputs.dump() + " " + r.outputs.dump() +
                  " " + r.message);
  return out;
}

TEST(SweepDesign, LatinHypercubeHasOnePointInEachStratumOfEachDimension) {
  const int n = 50;
  const Eigen::MatrixXd u = DesignUniforms(Design::kLatinHypercube, n, 3, 7);
  for (int d = 0; d < 3; ++d) {
    std::set<int> strata;
    for (int j = 0; j < n; ++j) {
      ASSERT_GT(u(j, d), 0.0);
      ASSERT_LT(u(j, d), 1.0);
      strata.insert(static_cast<int>(u(j, d) * n));
    }
    EXPECT_EQ(strata.size(), static_cast<std::size_t>(n)) << "dimension " << d;
  }
  // Fixed by the seed alone; another seed is another design.
  EXPECT_EQ(u, DesignUniforms(Design::kLatinHypercube, n, 3, 7));
  EXPECT_NE(u, DesignUniforms(Design::kLatinHypercube, n, 3, 8));
}

TEST(SweepDesign, RandomAndSobolDesignsAreUniformAndReproducible) {
  for (Design d : {Design::kRandom, Design::kSobol}) {
    const Eigen::MatrixXd u = DesignUniforms(d, 4096, 2, 11);
    EXPECT_EQ(u, DesignUniforms(d, 4096, 2, 11));
    EXPECT_GT(u.minCoeff(), 0.0);
    EXPECT_LT(u.maxCoeff(), 1.0);
    for (int k = 0; k < 2; ++k) {
      // Mean 1/2 and variance 1/12: within 4 standard errors for random, far closer for Sobol.
      const double tolerance = d == Design::kRandom ? 4.0 * std::sqrt(1.0 / 12.0 / 4096) : 2e-3;
      EXPECT_NEAR(u.col(k).mean(), 0.5, tolerance) << ToString(d);
      EXPECT_NEAR((u.col(k).array() - 0.5).square().mean(), 1.0 / 12.0, 4e-3) << ToString(d);
    }
    // Each quarter of the square holds a quarter of the points.
    int low_low = 0;
    for (int j = 0; j < 4096; ++j) low_low += u(j, 0) < 0.5 && u(j, 1) < 0.5;
    EXPECT_NEAR(low_low / 4096.0, 0.25, d == Design::kRandom ? 0.03 : 1e-3) << ToString(d);
  }
}

TEST_F(SweepTest, SampledFactorsFollowTheirDistributions) {
  const std::string factors =
      "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"normal\"\nmean = 27.43\nstd = 2.0\n"
      "[[factor]]\nkey = \"structure.pitch_damping\"\ndistribution = \"normal\"\nmean = 0.03\nstd = 0.02\nmin = 0.0\n"
      "[[factor]]\nkey = \"structure.friction_moment\"\ndistribution = \"lognormal\"\nmean = 2.0\nstd = 0.5\n"
      "[[factor]]\nkey = \"flow.velocity\"\ndistribution = \"uniform\"\nmin = 16.0\nmax = 20.0\n";
  const SweepSpec spec = ReadSweepSpec(SimulateSpec("s.toml", factors, 2000));
  ASSERT_EQ(spec.total_points(), 2000);
  std::vector<double> c, p, m, u;
  for (std::int64_t i = 0; i < spec.total_points(); ++i) {
    const PointInputs in = InputsOf(spec, i);
    c.push_back(in.values["structure.plunge_damping"]);
    p.push_back(in.values["structure.pitch_damping"]);
    m.push_back(in.values["structure.friction_moment"]);
    u.push_back(in.values["flow.velocity"]);
  }
  auto mean = [](const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()).mean(); };
  auto stdev = [&](const std::vector<double>& v) {
    const double a = mean(v);
    double s = 0;
    for (double x : v) s += (x - a) * (x - a);
    return std::sqrt(s / (v.size() - 1));
  };
  EXPECT_NEAR(mean(c), 27.43, 0.02);
  EXPECT_NEAR(stdev(c), 2.0, 0.05);
  // Truncated at 0: never below, and the mean of a normal truncated at -1.5 sigma.
  EXPECT_GE(*std::min_element(p.begin(), p.end()), 0.0);
  const double alpha = -1.5, phi = std::exp(-0.5 * alpha * alpha) / std::sqrt(2 * M_PI), Z = 0.5 * std::erfc(alpha / std::sqrt(2.0));
  EXPECT_NEAR(mean(p), 0.03 + 0.02 * phi / Z, 3e-4);
  // Lognormal given by the mean and std of the value.
  EXPECT_NEAR(mean(m), 2.0, 0.02);
  EXPECT_NEAR(stdev(m), 0.5, 0.03);
  EXPECT_GT(*std::min_element(m.begin(), m.end()), 0.0);
  EXPECT_GE(*std::min_element(u.begin(), u.end()), 16.0);
  EXPECT_LE(*std::max_element(u.begin(), u.end()), 20.0);
  EXPECT_NEAR(mean(u), 18.0, 0.01);
}

TEST_F(SweepTest, TheCamPolynomialIsSampledWithTheCovarianceOfItsFit) {
  // A fit.json as lco fit-cam writes it: k0 and c1..c2 with standard errors and correlations.
  Write("fit.json", R"({"fit": {"k0": 6.8, "normalized": [1.1, 96.0], "k0_standard_error": 0.1,
      "normalized_standard_errors": [0.5, 4.0], "covariance_ok": true,
      "correlation": [[1.0, 0.6, -0.3], [0.6, 1.0, 0.2], [-0.3, 0.2, 1.0]]}})");
  const SweepSpec spec = ReadSweepSpec(SimulateSpec("s.toml", "[[factor]]\ndistribution = \"fit-cam\"\nfile = \"fit.json\"\n", 4000));
  const std::vector<std::string> names = spec.input_names();
  ASSERT_EQ(names, (std::vector<std::string>{"structure.pitch_stiffness.k0", "structure.pitch_stiffness.normalized[1]",
                                             "structure.pitch_stiffness.normalized[2]"}));
  Eigen::MatrixXd x(4000, 3);
  for (int i = 0; i < 4000; ++i) {
    const PointInputs in = InputsOf(spec, i);
    for (int k = 0; k < 3; ++k) x(i, k) = in.values[names[k]];
  }
  const Eigen::RowVector3d mean = x.colwise().mean();
  EXPECT_NEAR(mean(0), 6.8, 0.005);
  EXPECT_NEAR(mean(1), 1.1, 0.03);
  EXPECT_NEAR(mean(2), 96.0, 0.2);
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  const Eigen::Matrix3d cov = centred.transpose() * centred / 3999.0;
  const Eigen::Vector3d se(0.1, 0.5, 4.0);
  const double expected[3][3] = {{1.0, 0.6, -0.3}, {0.6, 1.0, 0.2}, {-0.3, 0.2, 1.0}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(cov(i, i)) / se(i), 1.0, 0.05) << i;
    for (int k = 0; k < i; ++k) EXPECT_NEAR(cov(i, k) / (se(i) * se(k)), expected[i][k], 0.05) << i << "," << k;
  }
  // The point's case takes the sampled polynomial.
  const PointInputs in = InputsOf(spec, 5);
  const config::Case c = config::ParseCase(spec.case_text, spec.case_path.string(), in.overrides);
  EXPECT_DOUBLE_EQ(c.structure.pitch_stiffness[0], in.values[names[0]].get<double>());
  EXPECT_NEAR(c.structure.pitch_stiffness[2] / c.structure.pitch_stiffness[0], in.values[names[2]].get<double>(), 1e-9);
}

TEST_F(SweepTest, TheGridRunsLastFactorFastestWithTheSameSamplesAtEveryGridPoint) {
  const SweepSpec spec = ReadSweepSpec(SimulateSpec(
      "s.toml",
      "[[factor]]\nkey = \"flow.velocity\"\nvalues = [16.0, 18.0]\n"
      "[[factor]]\nkey = \"structure.friction_moment\"\nfrom = 0.0\nto = 4.0\nstep = 2.0\n"
      "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"normal\"\nmean = 27.43\nstd = 2.0\n",
      4));
  ASSERT_EQ(spec.grid_points(), 6);
  ASSERT_EQ(spec.total_points(), 24);
  const PointInputs a = InputsOf(spec, 4 * 1 + 2), b = InputsOf(spec, 4 * 5 + 2);
  EXPECT_EQ(a.values["flow.velocity"], 16.0);
  EXPECT_EQ(a.values["structure.friction_moment"], 2.0);
  EXPECT_EQ(b.values["flow.velocity"], 18.0);
  EXPECT_EQ(b.values["structure.friction_moment"], 4.0);
  EXPECT_EQ(a.values["structure.plunge_damping"], b.values["structure.plunge_damping"]);
  EXPECT_NE(InputsOf(spec, 0).values["structure.plunge_damping"], InputsOf(spec, 1).values["structure.plunge_damping"]);
  // Without samples a random factor stays at its nominal value.
  const SweepSpec grid = ReadSweepSpec(SimulateSpec(
      "g.toml", "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"normal\"\nmean = 27.43\nstd = 2.0\n"));
  ASSERT_EQ(grid.total_points(), 1);
  EXPECT_EQ(InputsOf(grid, 0).values["structure.plunge_damping"], 27.43);
}

TEST_F(SweepTest, BadSpecsAreOneLineNamingTheFileAndKey) {
  const std::string head = "[sweep]\n" + Case() + "analysis = \"simulate\"\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "sample = 3\n", "sweep.sample: unknown key"},
      {"[sweep]\ncase = \"nowhere.toml\"\n", "sweep.case: no case file"},
      {head + "analysis = \"couple\"\n", ""},  // Duplicate key: the TOML parser's line.
      {"[sweep]\n" + Case() + "analysis = \"couple\"\n[analysis]\nmodel = \"rans\"\n", "analysis.model: \"rans\" is not one of"},
      {"[sweep]\n" + Case() + "analysis = \"couple\"\n[analysis]\naero = \"theodorsen\"\n", "analysis.aero: unknown key"},
      {head + "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"gauss\"\n",
       "factor[1].distribution: \"gauss\" is not one of"},
      {head + "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"normal\"\nmean = 1.0\nstd = -1.0\n",
       "factor[1].std: -1 must be > 0"},
      {head + "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"normal\"\nstd = 1.0\n",
       "factor[1].mean: required for distribution \"normal\""},
      {head + "[[factor]]\nkey = \"structure.plunge_dampin\"\nvalues = [1.0]\n", "structure.plunge_dampin"},
      {head + "[[factor]]\nkey = \"structure.plunge_damping\"\nvalues = [-1.0]\n", "structure.plunge_damping"},
      {head + "[[factor]]\nkey = \"flow.velocity\"\nvalues = [1.0]\n[[factor]]\nkey = \"flow.velocity\"\nvalues = [2.0]\n",
       "factor[2].key: \"flow.velocity\" is already set by factor[1]"},
      {head + "samples = 10\n", "sweep.samples: 10 samples but no random factor"},
      {head + "[[requirement]]\noutput = \"fold_velocity_m_s\"\nmin = 15.0\n",
       "requirement[1].output: \"fold_velocity_m_s\" is not an output of simulate"},
      {head + "[[requirement]]\noutput = \"pitch_amplitude_rad\"\n", "requirement[1]: needs min and/or max"},
      {head + "[analysis]\nfrom = 10.0\n", "analysis.from: unknown key"},
      {"[sweep]\n" + Case() + "analysis = \"branch\"\n[analysis]\nfrom = 20.0\nto = 10.0\n", "analysis."},
      {head + "[[factor]]\ndistribution = \"fit-cam\"\nfile = \"none.json\"\n", "factor[1].file"},
  };
  for (const auto& [text, part] : cases) {
    const std::string e = Complaint(text);
    EXPECT_NE(e, "") << text;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    EXPECT_NE(e.find("bad.toml"), std::string::npos) << e;
    EXPECT_NE(e.find(part), std::string::npos) << "expected \"" << part << "\" in: " << e;
  }
}

TEST_F(SweepTest, ABranchPointIsTheBifurcationStudyOfItsCase) {
  const SweepSpec spec = ReadSweepSpec(
      Write("b.toml", "[sweep]\n" + Case() + "analysis = \"branch\"\n[analysis]\nfrom = 10.0\nto = 24.0\n"
                      "aero = \"quasi-steady\"\n[[factor]]\nkey = \"structure.friction_moment\"\nvalues = [0.0, 2.0]\n"));
  const PointRow row = RunPoint(spec, 1);
  ASSERT_EQ(row.status, PointStatus::kDone) << row.message;
  // The same study, run directly on the case with M_f = 2 N m.
  const config::Case c = config::LoadCase(spec.case_path, {config::Override("aero.model=quasi-steady", "test"),
                                                           config::Override("structure.friction_moment=2.0", "test")});
  const coupling::VelocityFamily family(config::MakeSystem(c));
  const hb::BifurcationSummary s = hb::RunBifurcationStudy(family, spec.branch);
  double fold = HUGE_VAL, max_pitch = 0.0;
  for (const auto& b : s.branches) {
    for (const auto& sp : b.special) fold = sp.type == "fold" ? std::min(fold, sp.lambda) : fold;
    for (const auto& p : b.points) max_pitch = p.floquet.stable ? std::max(max_pitch, p.amplitude[1]) : max_pitch;
  }
  EXPECT_EQ(row.outputs["fold_velocity_m_s"].get<double>(), fold);
  EXPECT_EQ(row.outputs["max_pitch_amplitude_rad"].get<double>(), max_pitch);
  EXPECT_TRUE(row.outputs["hopf_velocity_m_s"].is_null());  // NATA: no Hopf point in range.
  // Friction delays the onset (15.28 m/s against 14.02 without, studies/nata-analytic).
  EXPECT_GT(fold, 15.0);
  EXPECT_LT(fold, 15.6);
  // The envelope: no stable LCO below the fold, one at the top of the range.
  const nlohmann::json& e = row.outputs["envelope"];
  ASSERT_EQ(e["velocity_m_s"].size(), 29u);
  EXPECT_TRUE(e["pitch_amplitude_rad"][0].is_null());
  EXPECT_NEAR(e["pitch_amplitude_rad"][28].get<double>(), max_pitch, 1e-3);
}

TEST_F(SweepTest, ThreadsGiveTheSameStoreAsOneJobAndResumeComputesOnlyWhatIsMissing) {
  const fs::path path = SimulateSpec(
      "s.toml",
      "[[factor]]\nkey = \"structure.friction_moment\"\nvalues = [0.0, 3.0]\n"
      "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"normal\"\nmean = 27.43\nstd = 2.0\n",
      3);
  const SweepSpec spec = ReadSweepSpec(path);
  fs::create_directories(tmp_ / "one");
  fs::create_directories(tmp_ / "two");
  fs::create_directories(tmp_ / "resumed");
  SweepStore one = SweepStore::OpenForSpec(tmp_ / "one", spec);
  const SweepRunSummary s1 = RunSweep(spec, one, Jobs(1));
  EXPECT_EQ(s1.computed, 6);
  EXPECT_EQ(s1.done, 6);
  SweepStore two = SweepStore::OpenForSpec(tmp_ / "two", spec);
  RunSweep(spec, two, Jobs(2));
  EXPECT_EQ(Results(one), Results(two));
  // A store that holds some points (as a killed sweep leaves it): only the others are computed.
  {
    SweepStore partial = SweepStore::OpenForSpec(tmp_ / "resumed", spec);
    partial.Insert(RunPoint(spec, 4), "test");
    partial.Insert(RunPoint(spec, 1), "test");
  }
  SweepStore resumed = SweepStore::OpenForSpec(tmp_ / "resumed", spec);
  EXPECT_EQ(resumed.Missing(), (std::vector<std::int64_t>{0, 2, 3, 5}));
  const SweepRunSummary s3 = RunSweep(spec, resumed, Jobs(2));
  EXPECT_EQ(s3.already, 2);
  EXPECT_EQ(s3.computed, 4);
  EXPECT_EQ(Results(resumed), Results(one));
  // A point is written once.
  EXPECT_THROW(resumed.Insert(RunPoint(spec, 0), "test"), std::runtime_error);
}

TEST_F(SweepTest, AStoreOfAnotherSpecIsRefusedNamingTheDifference) {
  const SweepSpec a = ReadSweepSpec(SimulateSpec("a.toml", "[[factor]]\nkey = \"flow.velocity\"\nvalues = [17.0]\n"));
  fs::create_directories(tmp_ / "out");
  SweepStore::OpenForSpec(tmp_ / "out", a);
  const SweepSpec b = ReadSweepSpec(SimulateSpec("a.toml", "[[factor]]\nkey = \"flow.velocity\"\nvalues = [17.5]\n"));
  try {
    SweepStore::OpenForSpec(tmp_ / "out", b);
    ADD_FAILURE() << "another spec was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds a sweep of another spec (spec:"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(SweepStore::OpenForSpec(tmp_ / "out", a));
}

TEST_F(SweepTest, FailedAndInvalidPointsAreRecordedNotFatal) {
  // 40 m/s with the linear structure diverges; a negative damping is not a valid case.
  const fs::path path = SimulateSpec("s.toml",
                                     "[[factor]]\nkey = \"flow.velocity\"\nvalues = [18.0, 40.0]\n"
                                     "[[factor]]\nkey = \"structure.plunge_damping\"\nvalues = [27.43, -1.0]\n");
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("velocity = 18.0\n"), 16, "structure = \"linear\"\n");
  Write("s.toml", text);
  // The nominal point (the first of each grid factor) is valid, so the spec reads.
  const SweepSpec spec = ReadSweepSpec(path);
  fs::create_directories(tmp_ / "out");
  SweepStore store = SweepStore::OpenForSpec(tmp_ / "out", spec);
  const SweepRunSummary s = RunSweep(spec, store, Jobs(2));
  EXPECT_EQ(s.done, 1);
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(s.skipped, 2);
  const std::vector<PointRow> rows = store.Rows();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].status, PointStatus::kDone);
  EXPECT_EQ(rows[0].outputs["verdict"], "decaying");  // No cam hardening: no LCO.
  EXPECT_EQ(rows[0].outputs["lco"], 0);
  EXPECT_TRUE(rows[0].outputs["pitch_amplitude_rad"].is_null());
  EXPECT_EQ(rows[2].status, PointStatus::kFailed);
  EXPECT_NE(rows[2].message.find("diverged"), std::string::npos) << rows[2].message;
  EXPECT_TRUE(rows[2].outputs.empty());  // Never a number.
  EXPECT_EQ(rows[1].status, PointStatus::kSkipped);
  EXPECT_NE(rows[1].message.find("structure.plunge_damping"), std::string::npos) << rows[1].message;
}

}  // namespace
}  // namespace lcokit::sweep
