// Spot checks with the analytic Jones-Wagner flow module (fast): started on the predicted cycles,
// the coupled runs reproduce the branch to the coupled scheme's step error and settle within a
// few cycles; below the fold the cycle decays; the points asked for are checked.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "lcokit/config/case.h"
#include "lcokit/core/error.h"
#include "lcokit/io/bifurcation_output.h"
#include "lcokit/io/output_folder.h"
#include "lcokit/spot/spot_check.h"

namespace lcokit::spot {
namespace {

namespace fs = std::filesystem;

class SpotCheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string pattern = (fs::temp_directory_path() / "lcokit_spot_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    tmp_ = new fs::path(pattern);
    // The Jones-Wagner branch 10-24 m/s, as lco branch writes it.
    const fs::path cwd = fs::current_path();
    fs::current_path(LCOKIT_SOURCE_DIR);
    const config::Case c = config::LoadCase("models/nata.toml", {config::Override("aero.model=theodorsen", "test")});
    hb::BifurcationStudyOptions study;
    study.from = 10.0;
    study.to = 24.0;
    const coupling::VelocityFamily family(config::MakeSystem(c));
    const hb::BifurcationSummary s = hb::RunBifurcationStudy(family, study);
    const io::OutputFolder out = io::OutputFolder::Prepare(*tmp_ / "branch", "test");
    io::WriteBifurcation(out, c, {"flow.velocity", 10.0, 24.0, study}, s);
    fs::current_path(cwd);
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*tmp_, ignored);
    delete tmp_;
  }
  void SetUp() override { fs::current_path(LCOKIT_SOURCE_DIR); }
  static fs::path* tmp_;
};
fs::path* SpotCheck::tmp_ = nullptr;

TEST_F(SpotCheck, StartedOnThePredictedCycleTheCoupledRunIsTheBranchWithinTheStepError) {
  const BranchRun branch = LoadBranch(*tmp_ / "branch");
  SpotCheckOptions o;
  o.points = {"fold", "max-amplitude"};
  o.at = {18.0, 21.5};
  o.model = "theodorsen";
  o.out = *tmp_ / "checks";
  o.jobs = 2;
  const std::vector<CheckPoint> points = PickPoints(branch, o);
  ASSERT_EQ(points.size(), 5u);  // Below and above the fold, the largest amplitude, 18, 21.5.
  EXPECT_EQ(points[0].kind, CheckKind::kDecay);
  EXPECT_NEAR(points[0].velocity, 16.4473 - 0.5, 1e-3);
  const std::vector<CheckResult> results = RunSpotChecks(branch, points, o);
  for (const CheckResult& r : results) {
    EXPECT_EQ(r.status, "pass") << r.point.name << ": " << r.message;
    if (r.point.kind != CheckKind::kPersist) continue;
    // The coupled scheme at 4 ms against harmonic balance (converged): its own step error, 0.1-0.2 %
    // (studies/rom/RESULTS.md, the coupling of the Jones-Wagner model).
    EXPECT_LT(std::abs(r.pitch_error), 3e-3) << r.point.name;
    EXPECT_LT(std::abs(r.plunge_error), 3e-3) << r.point.name;
    EXPECT_LT(std::abs(r.frequency_error), 3e-3) << r.point.name;
    // Started on the cycle it settles within a few cycles (a release at 0.2 rad needs tens).
    EXPECT_LE(r.cycles_after_release, 8) << r.point.name;
    EXPECT_TRUE(fs::exists(o.out / r.point.name / "check.json"));
  }
  // The prediction at 18 m/s is the branch's (Newton from its nearest point).
  ASSERT_EQ(points[3].name, "at-18");
  EXPECT_NEAR(points[3].predicted_pitch, 0.1296, 1e-3);
}

TEST_F(SpotCheck, AStartOnTheFoldsCycleDecaysBelowTheFoldAndTheCheckSaysSo) {
  const BranchRun branch = LoadBranch(*tmp_ / "branch");
  SpotCheckOptions o;
  o.points = {"fold"};
  o.model = "theodorsen";
  o.out = *tmp_ / "fold";
  std::vector<CheckPoint> points = PickPoints(branch, o);
  ASSERT_EQ(points[0].kind, CheckKind::kDecay);
  const std::vector<CheckResult> r = RunSpotChecks(branch, {points[0]}, o);
  EXPECT_EQ(r[0].status, "pass") << r[0].message;
  EXPECT_LT(r[0].growth_per_cycle, -o.settle_tolerance);
  // The same start 0.5 m/s above the fold (on the fold's cycle, not the cycle there) does not
  // decay: a decay check there fails, as it must when the fold is lower than predicted.
  CheckPoint wrong = points[0];
  wrong.velocity = 17.0;
  wrong.name = "wrong";
  const std::vector<CheckResult> w = RunSpotChecks(branch, {wrong}, o);
  EXPECT_EQ(w[0].status, "fail") << w[0].message;
}

TEST_F(SpotCheck, ABranchWithARomIsReadAgainAndItsFileChecked) {
  const fs::path rom = *tmp_ / "copy.rom.json";
  fs::copy_file("models/nata-sa.rom.json", rom, fs::copy_options::overwrite_existing);
  const config::Case c = config::LoadCase("models/nata.toml", {config::Override("aero.model=rom:" + rom.string(), "test")});
  hb::BifurcationStudyOptions study;
  study.from = 14.0;
  study.to = 20.0;
  study.seeds = 1;
  const coupling::VelocityFamily family(config::MakeSystem(c));
  const hb::BifurcationSummary s = hb::RunBifurcationStudy(family, study);
  {
    const io::OutputFolder out = io::OutputFolder::Prepare(*tmp_ / "rom-branch", "test");
    io::WriteBifurcation(out, c, {"flow.velocity", 14.0, 20.0, study}, s);
  }
  const BranchRun b = LoadBranch(*tmp_ / "rom-branch");
  EXPECT_TRUE(b.c.aero.uses_rom());
  ASSERT_EQ(b.summary.branches.size(), s.branches.size());
  // The ROM file changed since the branch: refused, naming its checksum.
  std::ofstream(rom, std::ios::app) << " ";
  try {
    LoadBranch(*tmp_ / "rom-branch");
    ADD_FAILURE() << "a changed ROM file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("file_checksum"), std::string::npos) << e.what();
  }
}

TEST_F(SpotCheck, BadRequestsAreOneLineErrors) {
  auto complaint = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(complaint([&] { LoadBranch(*tmp_ / "nothing"); }).find("no branch.json"), std::string::npos);
  const BranchRun branch = LoadBranch(*tmp_ / "branch");
  SpotCheckOptions o;
  o.model = "theodorsen";
  o.at = {30.0};
  EXPECT_NE(complaint([&] { PickPoints(branch, o); }).find("outside the branch's range [10, 24]"), std::string::npos);
  o.at = {12.0};
  EXPECT_NE(complaint([&] { PickPoints(branch, o); }).find("12 m/s has no cycle on the branch"), std::string::npos);
  // At 18 m/s the unstable inner cycle (0.09 rad) is the one nearest 0.08 rad.
  o.at = {18.0};
  o.at_amplitude = 0.08;
  const std::string unstable = complaint([&] { PickPoints(branch, o); });
  EXPECT_NE(unstable.find("--at-amplitude: the cycle of pitch amplitude 0.0"), std::string::npos) << unstable;
  EXPECT_NE(unstable.find("is unstable: marching cannot confirm an unstable cycle"), std::string::npos) << unstable;
  o.at_amplitude = 0.13;  // The stable one.
  EXPECT_EQ(PickPoints(branch, o).size(), 1u);
  o.at_amplitude = 0.0;
  o.at = {};
  o.points = {"flutter"};
  EXPECT_NE(complaint([&] { PickPoints(branch, o); }).find("--points: \"flutter\""), std::string::npos);
  o.points = {"fold"};
  o.model = "rans";
  EXPECT_NE(complaint([&] { PickPoints(branch, o); }).find("--model"), std::string::npos);
}

}  // namespace
}  // namespace lcokit::spot
