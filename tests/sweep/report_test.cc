// The statistics of a sweep (sweep/report.h), the requirement logic (sweep/point.h) and the
// report and export writers (io/sweep_output.h) on planted points with hand-computed answers.
#include "lcokit/sweep/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lcokit/core/error.h"
#include "lcokit/io/sweep_output.h"
#include "lcokit/sweep/point.h"

namespace lcokit::sweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

PointRow Done(std::int64_t index, json inputs, json outputs) {
  PointRow p;
  p.index = index;
  p.inputs = std::move(inputs);
  p.outputs = std::move(outputs);
  return p;
}

PointRow NotDone(std::int64_t index, PointStatus status, const std::string& message,
                 json outputs = json::object()) {
  PointRow p;
  p.index = index;
  p.status = status;
  p.message = message;
  p.outputs = std::move(outputs);
  return p;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---- Judge ------------------------------------------------------------------------------------

TEST(Judge, MinMaxBothAndTheBoundsThemselves) {
  Requirement lo{"onset above 15", "fold_velocity_m_s", 15.0, std::nullopt, false};
  Requirement hi{"pitch below 0.2", "fold_velocity_m_s", std::nullopt, 0.2, false};
  Requirement both{"in [15, 20]", "fold_velocity_m_s", 15.0, 20.0, false};
  auto at = [](double v) { return Done(0, {}, {{"fold_velocity_m_s", v}}); };
  EXPECT_EQ(Judge(lo, at(15.0)), Verdict::kPass);  // The bound passes.
  EXPECT_EQ(Judge(lo, at(14.999)), Verdict::kFail);
  EXPECT_EQ(Judge(hi, at(0.2)), Verdict::kPass);
  EXPECT_EQ(Judge(hi, at(0.2001)), Verdict::kFail);
  EXPECT_EQ(Judge(both, at(17.0)), Verdict::kPass);
  EXPECT_EQ(Judge(both, at(14.0)), Verdict::kFail);
  EXPECT_EQ(Judge(both, at(20.5)), Verdict::kFail);
  EXPECT_EQ(Judge(lo, at(NAN)), Verdict::kFail);
}

TEST(Judge, EmptyOutputPassesOnlyWhenAllowed) {
  Requirement r{"no LCO below 15 m/s", "fold_velocity_m_s", 15.0, std::nullopt, false};
  const PointRow empty = Done(3, {}, {{"fold_velocity_m_s", nullptr}});
  EXPECT_EQ(Judge(r, empty), Verdict::kFail);
  r.pass_when_empty = true;
  EXPECT_EQ(Judge(r, empty), Verdict::kPass);
}

TEST(Judge, PointsNotDoneAreNotJudgedAndAMissingOutputIsAnError) {
  const Requirement r{"onset", "fold_velocity_m_s", 15.0, std::nullopt, false};
  // A failed point is not judged even if it carries a (stale) number.
  EXPECT_EQ(Judge(r, NotDone(1, PointStatus::kFailed, "lost", {{"fold_velocity_m_s", 3.0}})),
            Verdict::kNotJudged);
  EXPECT_EQ(Judge(r, NotDone(2, PointStatus::kSkipped, "bad case")), Verdict::kNotJudged);
  try {
    Judge(r, Done(7, {}, {{"hopf_velocity_m_s", 20.0}}));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "requirement \"onset\": point 7 has no output \"fold_velocity_m_s\"");
  }
  EXPECT_THROW(Judge(r, Done(7, {}, {{"fold_velocity_m_s", "fast"}})), std::invalid_argument);
}

TEST(PointStatus, RoundTripAndBadName) {
  for (PointStatus s : {PointStatus::kDone, PointStatus::kFailed, PointStatus::kSkipped})
    EXPECT_EQ(PointStatusFromString(ToString(s)), s);
  try {
    PointStatusFromString("finished");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "point status \"finished\" is not one of done, failed, skipped");
  }
}

// ---- Statistics -------------------------------------------------------------------------------

TEST(Statistics, QuantilesByLinearInterpolation) {
  const std::vector<double> x = {1, 2, 3, 4, 10};
  EXPECT_DOUBLE_EQ(Quantile(x, 0.0), 1.0);
  EXPECT_NEAR(Quantile(x, 0.05), 1.2, 1e-12);  // h = 0.2
  EXPECT_DOUBLE_EQ(Quantile(x, 0.5), 3.0);
  EXPECT_NEAR(Quantile(x, 0.95), 8.8, 1e-12);  // h = 3.8: 4 + 0.8 * 6
  EXPECT_DOUBLE_EQ(Quantile(x, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(Quantile({2.5}, 0.95), 2.5);
}

TEST(Statistics, WilsonIntervalAgainstHandComputedValues) {
  // 8 of 10, z = 1.959964 (z^2 = 3.841459): centre (0.8 + 0.192073) / 1.384146 = 0.716740,
  // half-width 1.416009 sqrt(0.016 + 0.009604) = 0.226578.
  const Interval a = WilsonInterval(8, 10);
  EXPECT_NEAR(a.lower, 0.490162, 1e-6);
  EXPECT_NEAR(a.upper, 0.943318, 1e-6);
  // 0 of 10: [0, (z^2/n) / (1 + z^2/n)] = [0, 0.384146 / 1.384146] = [0, 0.277533].
  const Interval b = WilsonInterval(0, 10);
  EXPECT_EQ(b.lower, 0.0);
  EXPECT_NEAR(b.upper, 0.277533, 1e-6);
  const Interval c = WilsonInterval(10, 10);
  EXPECT_NEAR(c.lower, 1.0 - 0.277533, 1e-6);
  EXPECT_EQ(c.upper, 1.0);
}

TEST(Statistics, AverageRanksOfTies) {
  EXPECT_EQ(AverageRanks({3, 1, 3, 2}), (std::vector<double>{3.5, 1, 3.5, 2}));
  EXPECT_EQ(AverageRanks({5, 5, 5}), (std::vector<double>{2, 2, 2}));
}

TEST(Statistics, SpearmanOnPlantedData) {
  // Monotone with ties in both samples at the same places: exactly +1 and -1.
  const std::vector<double> x = {1, 2, 2, 3, 5, 8};
  const std::vector<double> up = {10, 20, 20, 40, 41, 1000};
  const std::vector<double> down = {7, 3, 3, 1, 0.5, -4};
  EXPECT_NEAR(*SpearmanRho(x, up), 1.0, 1e-14);
  EXPECT_NEAR(*SpearmanRho(x, down), -1.0, 1e-14);
  // Without ties: 1 - 6 sum d^2 / (n (n^2 - 1)) = 1 - 24 / 120.
  EXPECT_NEAR(*SpearmanRho({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8, 1e-14);
  // A tie in x only: ranks (1, 2.5, 2.5, 4) against (1, 2, 3, 4): 4.5 / sqrt(4.5 * 5).
  EXPECT_NEAR(*SpearmanRho({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(22.5), 1e-14);
  EXPECT_FALSE(SpearmanRho({4, 4, 4}, {1, 2, 3}));  // No variation.
  EXPECT_FALSE(SpearmanRho({1}, {2}));
}

TEST(Statistics, KeyOutputsOfEachAnalysis) {
  EXPECT_EQ(KeyOutputs("branch").front(), "fold_velocity_m_s");
  EXPECT_EQ(KeyOutputs("couple"), KeyOutputs("simulate"));
  EXPECT_THROW(KeyOutputs("scan"), std::invalid_argument);
}

// ---- The summary ------------------------------------------------------------------------------

// Five done branch points with fold speeds 1, 2, 3, 4, 10 (+14 m/s), growing with the friction
// and falling with the damping; a constant factor; a failed point carrying a stale number, a
// skipped point and a done point without a fold.
ReportInput PlantedBranchSweep() {
  ReportInput in;
  in.name = "planted";
  in.analysis = "branch";
  in.factor_keys = {"structure.friction_moment", "structure.plunge_damping", "flow.density"};
  in.requirements = {
      {"no LCO below 15.5 m/s", "fold_velocity_m_s", 15.5, std::nullopt, false},
      {"no LCO below 15.5 m/s, none is fine", "fold_velocity_m_s", 15.5, std::nullopt, true}};
  const double folds[] = {15, 16, 17, 18, 24};
  for (int i = 0; i < 5; ++i) {
    in.rows.push_back(Done(10 - i,  // Any order: the summary sorts by index.
                           {{"structure.friction_moment", 1.0 * i},
                            {"structure.plunge_damping", 30.0 - i},
                            {"flow.density", 1.2}},
                           {{"fold_velocity_m_s", folds[i]},
                            {"hopf_velocity_m_s", nullptr},
                            {"max_pitch_amplitude_rad", 0.1 + 0.01 * i},
                            {"max_plunge_amplitude_m", 0.01}}));
  }
  in.rows.push_back(NotDone(2, PointStatus::kFailed, "branch lost at 17.2 m/s",
                            {{"fold_velocity_m_s", 1.0}, {"max_pitch_amplitude_rad", 99.0}}));
  in.rows.push_back(NotDone(3, PointStatus::kFailed, "branch lost at 17.2 m/s"));
  in.rows.push_back(NotDone(4, PointStatus::kFailed, "Newton did not converge"));
  in.rows.push_back(NotDone(1, PointStatus::kSkipped, "structure.plunge_damping = -1 is negative"));
  in.rows.push_back(Done(20,
                         {{"structure.friction_moment", 9.0},
                          {"structure.plunge_damping", 20.0},
                          {"flow.density", 1.2}},
                         {{"fold_velocity_m_s", nullptr},
                          {"hopf_velocity_m_s", nullptr},
                          {"max_pitch_amplitude_rad", 0.0},
                          {"max_plunge_amplitude_m", 0.0}}));
  in.total_points = 12;
  return in;
}

TEST(Summary, CountsThroughputAndDistributions) {
  ReportInput in = PlantedBranchSweep();
  in.wall_seconds = 4.0;
  in.points_this_run = 10;
  in.workers = 2;
  const json s = SweepSummary(in);
  EXPECT_EQ(s["counts"],
            json({{"total", 12}, {"done", 6}, {"failed", 3}, {"skipped", 1}, {"remaining", 2}}));
  EXPECT_DOUBLE_EQ(s["throughput"]["points_per_second"].get<double>(), 2.5);
  EXPECT_TRUE(SweepSummary(PlantedBranchSweep())["throughput"].is_null());
  const json& fold = s["outputs"]["fold_velocity_m_s"];
  // The failed point's 1.0 is not among them: 15, 16, 17, 18, 24 and one empty.
  EXPECT_EQ(fold["n"], 5);
  EXPECT_EQ(fold["empty"], 1);
  EXPECT_DOUBLE_EQ(fold["min"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(fold["max"].get<double>(), 24.0);
  EXPECT_NEAR(fold["mean"].get<double>(), 18.0, 1e-12);
  EXPECT_NEAR(fold["std"].get<double>(), std::sqrt(50.0 / 4), 1e-12);  // Deviations -3 -2 -1 0 6.
  EXPECT_NEAR(fold["q05"].get<double>(), 15.2, 1e-12);
  EXPECT_NEAR(fold["q50"].get<double>(), 17.0, 1e-12);
  EXPECT_NEAR(fold["q95"].get<double>(), 22.8, 1e-12);
  // ceil(sqrt(5)) = 3 bins of 3 m/s over [15, 24], the last closed.
  EXPECT_EQ(fold["histogram"]["edges"], json({15.0, 18.0, 21.0, 24.0}));
  EXPECT_EQ(fold["histogram"]["counts"], json({3, 1, 1}));
  // All empty: counted, no statistics.
  const json& hopf = s["outputs"]["hopf_velocity_m_s"];
  EXPECT_EQ(hopf["n"], 0);
  EXPECT_EQ(hopf["empty"], 6);
  EXPECT_TRUE(hopf["q50"].is_null());
  EXPECT_TRUE(hopf["histogram"].is_null());
  EXPECT_NEAR(s["outputs"]["max_pitch_amplitude_rad"]["max"].get<double>(), 0.14,
              1e-12);  // Not 99.
}

TEST(Summary, RequirementsPassRatesAndIntervals) {
  const json s = SweepSummary(PlantedBranchSweep());
  // Done points: folds 15 (fail), 16, 17, 18, 24 (pass) and one without a fold.
  const json& strict = s["requirements"][0];
  EXPECT_EQ(strict["judged"], 6);
  EXPECT_EQ(strict["pass"], 4);
  EXPECT_EQ(strict["fail"], 2);
  EXPECT_EQ(strict["empty"], 1);
  EXPECT_EQ(strict["failing_points"], json({10, 20}));  // Fold 15 at index 10; no fold at 20.
  EXPECT_NEAR(strict["pass_rate"].get<double>(), 4.0 / 6, 1e-12);
  const Interval w = WilsonInterval(4, 6);
  EXPECT_DOUBLE_EQ(strict["interval_95"][0].get<double>(), w.lower);
  EXPECT_DOUBLE_EQ(strict["interval_95"][1].get<double>(), w.upper);
  // Hand computed: p = 2/3, n = 6: 0.29999 - 0.90323.
  EXPECT_NEAR(w.lower, 0.299993, 1e-6);
  EXPECT_NEAR(w.upper, 0.903229, 1e-6);
  const json& lenient = s["requirements"][1];
  EXPECT_EQ(lenient["pass"], 5);
  EXPECT_EQ(lenient["failing_points"], json({10}));
}

TEST(Summary, FailingPointsListedUpToTwenty) {
  ReportInput in;
  in.analysis = "simulate";
  in.requirements = {{"small", "pitch_amplitude_rad", std::nullopt, 0.1, false}};
  for (int i = 0; i < 30; ++i)
    in.rows.push_back(Done(i, json::object(), {{"pitch_amplitude_rad", i < 25 ? 0.2 : 0.05}}));
  in.total_points = 30;
  const json r = SweepSummary(in)["requirements"][0];
  EXPECT_EQ(r["fail"], 25);
  ASSERT_EQ(r["failing_points"].size(), 20u);
  EXPECT_EQ(r["failing_points"][19], 19);
}

TEST(Summary, WorstPointsAndSensitivity) {
  const json s = SweepSummary(PlantedBranchSweep());
  const json& worst = s["worst_points"];
  EXPECT_EQ(worst["output"], "fold_velocity_m_s");
  EXPECT_EQ(worst["order"], "lowest");
  ASSERT_EQ(worst["points"].size(), 5u);  // The done points with a fold; not the failed 1.0.
  EXPECT_EQ(worst["points"][0]["index"], 10);
  EXPECT_DOUBLE_EQ(worst["points"][0]["value"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(worst["points"][0]["inputs"]["structure.plunge_damping"].get<double>(), 30.0);
  EXPECT_EQ(worst["points"][4]["index"], 6);
  // Fold speed: rises with friction, falls with damping (5 points with a fold); density does
  // not vary.
  const json& fold = s["sensitivity"]["fold_velocity_m_s"];
  ASSERT_EQ(fold.size(), 3u);
  EXPECT_EQ(fold[0]["factor"], "structure.friction_moment");
  EXPECT_NEAR(fold[0]["rho"].get<double>(), 1.0, 1e-14);
  EXPECT_EQ(fold[0]["n"], 5);
  EXPECT_NEAR(fold[1]["rho"].get<double>(), -1.0, 1e-14);
  EXPECT_TRUE(fold[2]["rho"].is_null());
  EXPECT_EQ(fold[2]["n"], 5);
  // Hopf speed: never a number, so no coefficient and n = 0.
  EXPECT_TRUE(s["sensitivity"]["hopf_velocity_m_s"][0]["rho"].is_null());
  EXPECT_EQ(s["sensitivity"]["hopf_velocity_m_s"][0]["n"], 0);
  // The pitch amplitude over all 6 done points (index 20 has 0.0 at friction 9): ranks tie-free.
  EXPECT_EQ(s["sensitivity"]["max_pitch_amplitude_rad"][0]["n"], 6);
}

TEST(Summary, FailureMessagesGroupedInIndexOrder) {
  const json f = SweepSummary(PlantedBranchSweep())["failures"];
  EXPECT_EQ(f["failed"], 3);
  EXPECT_EQ(f["skipped"], 1);
  EXPECT_EQ(f["distinct"], 3);
  ASSERT_EQ(f["messages"].size(), 3u);
  EXPECT_EQ(f["messages"][0], json({{"status", "skipped"},
                                    {"message", "structure.plunge_damping = -1 is negative"},
                                    {"count", 1},
                                    {"first_index", 1}}));
  EXPECT_EQ(f["messages"][1]["message"], "branch lost at 17.2 m/s");
  EXPECT_EQ(f["messages"][1]["count"], 2);
  EXPECT_EQ(f["messages"][2]["message"], "Newton did not converge");

  ReportInput many;
  many.analysis = "couple";
  for (int i = 0; i < 14; ++i)
    many.rows.push_back(
        NotDone(i, PointStatus::kFailed, "diverged at t = " + std::to_string(i % 12)));
  const json g = SweepSummary(many)["failures"];
  EXPECT_EQ(g["distinct"], 12);
  ASSERT_EQ(g["messages"].size(), 10u);
  EXPECT_EQ(g["messages"][0]["count"], 2);  // Indices 0 and 12.
  EXPECT_EQ(g["messages"][9]["message"], "diverged at t = 9");
  EXPECT_TRUE(SweepSummary(many)["outputs"].empty());
}

// Envelopes on the grid 10, 12, 14 m/s: no LCO at 10; pitch 0.1..0.5 at 12 (all five points);
// at 14 only two points, 0.6 and 0.8. Plunge a tenth of the pitch.
ReportInput PlantedEnvelopes() {
  ReportInput in;
  in.analysis = "branch";
  const double at12[] = {0.3, 0.1, 0.5, 0.2, 0.4};
  for (int i = 0; i < 5; ++i) {
    json pitch = {nullptr, at12[i], i == 1 ? json(0.6) : i == 3 ? json(0.8) : json(nullptr)};
    json plunge = json::array();
    for (const auto& a : pitch)
      plunge.push_back(a.is_null() ? json(nullptr) : json(0.1 * a.get<double>()));
    in.rows.push_back(Done(i, json::object(),
                           {{"fold_velocity_m_s", 11.0},
                            {"envelope",
                             {{"velocity_m_s", {10.0, 12.0, 14.0}},
                              {"pitch_amplitude_rad", pitch},
                              {"plunge_amplitude_m", plunge}}}}));
  }
  in.rows.push_back(Done(5, json::object(),
                         {{"envelope",
                           {{"velocity_m_s", {10.0, 20.0}},
                            {"pitch_amplitude_rad", {1.0, 1.0}},
                            {"plunge_amplitude_m", {1.0, 1.0}}}}}));
  in.rows.push_back(NotDone(6, PointStatus::kFailed, "lost",
                            {{"envelope",
                              {{"velocity_m_s", {10.0, 12.0, 14.0}},
                               {"pitch_amplitude_rad", {9.0, 9.0, 9.0}},
                               {"plunge_amplitude_m", {9.0, 9.0, 9.0}}}}}));
  in.total_points = 7;
  return in;
}

TEST(Summary, EnvelopeBandsOnPlantedEnvelopes) {
  const json e = SweepSummary(PlantedEnvelopes())["envelope"];
  EXPECT_EQ(e["velocity_m_s"], json({10.0, 12.0, 14.0}));
  EXPECT_EQ(e["points"], 5);
  EXPECT_EQ(e["points_off_grid"], 1);
  EXPECT_EQ(e["stable_lco_points"], json({0, 5, 2}));
  EXPECT_EQ(e["stable_lco_fraction"], json({0.0, 1.0, 0.4}));
  const json& a = e["pitch_amplitude_rad"];
  EXPECT_TRUE(a["q50"][0].is_null());
  EXPECT_NEAR(a["q05"][1].get<double>(), 0.12, 1e-12);
  EXPECT_NEAR(a["q50"][1].get<double>(), 0.30, 1e-12);
  EXPECT_NEAR(a["q95"][1].get<double>(), 0.48, 1e-12);
  EXPECT_NEAR(a["q05"][2].get<double>(), 0.61, 1e-12);
  EXPECT_NEAR(a["q50"][2].get<double>(), 0.70, 1e-12);
  EXPECT_NEAR(a["q95"][2].get<double>(), 0.79, 1e-12);
  EXPECT_NEAR(e["plunge_amplitude_m"]["q95"][1].get<double>(), 0.048, 1e-12);
  EXPECT_TRUE(SweepSummary(PlantedBranchSweep())["envelope"].is_null());
}

// ---- Export and report ------------------------------------------------------------------------

TEST(Export, CsvColumnsQuotingAndEmptyCells) {
  ReportInput in;
  in.analysis = "simulate";
  in.factor_keys = {"flow.velocity", "structure.friction_moment"};
  in.rows.push_back(NotDone(2, PointStatus::kFailed, "diverged, \"blew up\" at t = 3"));
  in.rows.back().inputs = {{"flow.velocity", 20.0}};
  in.rows.push_back(Done(0,
                         {{"flow.velocity", 18.0}, {"structure.friction_moment", 0.1234567890123}},
                         {{"pitch_amplitude_rad", 0.152},
                          {"frequency_hz", nullptr},
                          {"envelope", {{"velocity_m_s", {1.0}}}}}));
  in.rows.push_back(Done(1, {{"flow.velocity", 19.0}, {"structure.friction_moment", 2.0}},
                         {{"cycles_measured", 12}, {"pitch_amplitude_rad", 0.16}}));
  std::ostringstream os;
  io::WriteSweepExport(os, in, "csv");
  // Outputs in the order first seen: index 0's (stored alphabetically), then index 1's new one.
  EXPECT_EQ(os.str(),
            "index,flow.velocity,structure.friction_moment,frequency_hz,pitch_amplitude_rad,"
            "cycles_measured,status,message\n"
            "0,18,0.123456789,,0.152,,done,\n"
            "1,19,2,,0.16,12,done,\n"
            "2,20,,,,,failed,\"diverged, \"\"blew up\"\" at t = 3\"\n");

  std::ostringstream js;
  io::WriteSweepExport(js, in, "json");
  const json j = json::parse(js.str());
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["index"], 0);
  EXPECT_DOUBLE_EQ(j[0]["structure.friction_moment"].get<double>(), 0.1234567890123);
  EXPECT_TRUE(j[0]["frequency_hz"].is_null());
  EXPECT_FALSE(j[0].contains("envelope"));
  EXPECT_EQ(j[2]["status"], "failed");
  EXPECT_TRUE(j[2]["structure.friction_moment"].is_null());
  EXPECT_EQ(j[2]["message"], "diverged, \"blew up\" at t = 3");

  try {
    io::WriteSweepExport(os, in, "xlsx");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--format: \"xlsx\" is not one of csv, json");
  }
}

class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lcokit_sweep_report_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  ReportInput Input() const {
    ReportInput in = PlantedBranchSweep();
    for (PointRow& p : PlantedEnvelopes().rows) {
      if (p.status != PointStatus::kDone || p.index == 5) continue;
      p.index += 100;
      p.inputs = {{"structure.friction_moment", 0.5 * p.index},
                  {"structure.plunge_damping", 25.0},
                  {"flow.density", 1.2}};
      p.outputs["hopf_velocity_m_s"] = 20.0 + p.index % 3;
      in.rows.push_back(p);
    }
    in.rows.push_back(NotDone(30, PointStatus::kFailed, "<script>alert(1)</script>"));
    in.total_points = static_cast<std::int64_t>(in.rows.size());
    return in;
  }
  fs::path dir_;
};

TEST_F(Report, WritesSummaryAndAPageWithoutPlots) {
  const ReportInput in = Input();
  const json summary = SweepSummary(in);
  io::WriteSweepReport(dir_, in, summary, false);
  EXPECT_EQ(json::parse(ReadFile(dir_ / "summary.json")), summary);
  const std::string html = ReadFile(dir_ / "report.html");
  EXPECT_NE(html.find("no LCO below 15.5 m/s"), std::string::npos);
  EXPECT_NE(html.find("fold_velocity_m_s"), std::string::npos);
  EXPECT_NE(html.find("structure.plunge_damping"), std::string::npos);
  EXPECT_NE(html.find("branch lost at 17.2 m/s"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);  // Messages escaped.
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_EQ(html.find("data:image/png"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // Self-contained: no link.
  EXPECT_FALSE(fs::exists(dir_ / "onset.png"));
}

TEST_F(Report, EmbedsThePlotsWhenGnuplotIsThere) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot missing";
  const ReportInput in = Input();
  io::WriteSweepReport(dir_, in, SweepSummary(in), true);
  for (const char* png : {"onset.png", "envelope.png", "sensitivity.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / png)) << png;
    EXPECT_GT(fs::file_size(dir_ / png), 1000u) << png;
  }
  const std::string html = ReadFile(dir_ / "report.html");
  std::size_t images = 0;
  for (auto pos = html.find("data:image/png;base64,"); pos != std::string::npos;
       pos = html.find("data:image/png;base64,", pos + 1))
    ++images;
  EXPECT_EQ(images, 3u);
  // The first embedded image decodes to a PNG: base64 of "\x89PNG\r\n\x1a\n" starts "iVBORw0KGgo".
  EXPECT_NE(html.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / ".plot.log"));
}

}  // namespace
}  // namespace lcokit::sweep
