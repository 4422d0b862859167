// lco train from-run: a coupled run's folder as a training dataset (rom::ReadCoupledRunDataset).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../aero/jones_wagner_rom.h"
#include "cli_test_util.h"
#include "lcokit/config/case.h"
#include "lcokit/rom/rom_fit.h"
#include "lcokit/rom/training_run.h"

namespace {

using namespace lcokit::testing;
namespace fs = std::filesystem;
namespace rom = lcokit::rom;

class TrainFromRun : public LcoBinaryTest {
 protected:
  // A coupled run with the analytic Jones-Wagner flow module (the structure free, 1.5 s).
  fs::path CoupledRun() {
    const fs::path run = tmp_ / "run";
    const Result r = Run({"couple", "models/nata.toml", "--model", "theodorsen", "--velocity", "18", "--alpha0", "0.2",
                          "--t-end", "1.5", "--no-plots", "--out", run.string()});
    EXPECT_EQ(r.code, 0) << r.err;
    return run;
  }
};

TEST_F(TrainFromRun, TheRecordIsTheRunsAndTheJonesWagnerRomPredictsItsLoads) {
  const fs::path run = CoupledRun();
  const fs::path ds = tmp_ / "ds";
  const Result r = Run({"train", "from-run", run.string(), "--no-plots", "--out", ds.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const rom::Dataset d = rom::ReadDataset(ds);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(run / "summary.json"));
  const double dt = summary["coupling"]["time_step_s"].get<double>();
  const int steps = summary["coupling"]["steps"].get<int>();
  EXPECT_EQ(static_cast<int>(d.record.size()), steps + 1);
  EXPECT_EQ(d.manifest.velocity, 18.0);
  EXPECT_EQ(d.manifest.flow_model, "theodorsen");
  EXPECT_EQ(d.manifest.source, "lco couple");
  EXPECT_NEAR(d.manifest.time_step, dt, 1e-15);
  // Times are steps of the run's own dt, not history.csv's microseconds.
  EXPECT_NEAR(d.record.t.back(), steps * dt, 1e-12);
  EXPECT_EQ(d.record.alpha.front(), 0.2);
  // cl = L / (q c span) from the loads of history.csv, at a sample in the middle.
  const std::size_t k = d.record.size() / 2;
  const double q_c_span = 0.5 * 1.225 * 18.0 * 18.0 * 0.2128 * 0.6;
  EXPECT_NEAR(d.record.cl[k], d.record.lift[k] / q_c_span, 1e-9 * std::abs(d.record.cl[k]) + 1e-12);
  // The flow was Jones-Wagner Theodorsen: the Jones-Wagner ROM (exact in the ROM's form) predicts
  // the record's loads from its motion to the coupled scheme's step error.
  const rom::RomPrediction p = rom::PredictRecord(JonesWagnerRom(-0.4), d);
  EXPECT_LT(p.nrmse_cl, 1e-3);
  EXPECT_LT(p.nrmse_cm, 1e-3);
  EXPECT_GT(p.nrmse_cl, 0.0);
}

TEST_F(TrainFromRun, BadInputIsOneLineAndExitTwo) {
  const fs::path out = tmp_ / "ds";
  fs::create_directories(tmp_ / "empty");
  ExpectRejected(Run({"train", "from-run", (tmp_ / "empty").string(), "--out", out.string()}), {"summary.json"}, out);
  const fs::path run = CoupledRun();
  // A history.csv without its accelerations.
  fs::copy(run, tmp_ / "cut", fs::copy_options::recursive);
  std::istringstream rows(ReadFile(run / "history.csv"));
  std::string line, text;
  while (std::getline(rows, line)) text += line.substr(0, line.find(",hddot_m_s2")) + "\n";
  Write("cut/history.csv", text);
  ExpectRejected(Run({"train", "from-run", (tmp_ / "cut").string(), "--out", out.string()}),
                 {"history.csv:1", "hddot_m_s2"}, out);
  // Another run's summary (another time step).
  fs::copy(run, tmp_ / "other", fs::copy_options::recursive);
  nlohmann::json s = nlohmann::json::parse(ReadFile(run / "summary.json"));
  s["coupling"]["time_step_s"] = 2.0 * s["coupling"]["time_step_s"].get<double>();
  Write("other/summary.json", s.dump(1));
  ExpectRejected(Run({"train", "from-run", (tmp_ / "other").string(), "--out", out.string()}),
                 {"history.csv:3", "not step 1"}, out);
  ExpectRejected(Run({"train", "from-run", run.string(), "--case", "no/such.toml", "--out", out.string()}),
                 {"--case", "no/such.toml"}, out);
}

}  // namespace
