// The binary with a ROM as the aerodynamic model (--aero rom:FILE, aero.model = "rom:FILE",
// lco couple --model rom:FILE): the runs work and name the ROM in their outputs; a run that leaves
// the ROM's envelope says so (one line on stderr, summary.json "rom_envelope", branch.json
// "outside_envelope" per point); bad ROMs are one line, exit 2, nothing written. The ROMs are
// hand-built (tests/aero/jones_wagner_rom.h): Jones-Wagner Theodorsen exactly, so that a ROM run
// is also checked against the theodorsen run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../aero/jones_wagner_rom.h"
#include "cli_test_util.h"

namespace {

using namespace lcokit::testing;
namespace fs = std::filesystem;
namespace aero = lcokit::aero;

class AeroRom : public LcoBinaryTest {
 protected:
  void SetUp() override {
    LcoBinaryTest::SetUp();
    rom_ = tmp_ / "jw.rom.json";
    aero::WriteRom(rom_, JonesWagnerRom(-0.4));
  }
  // A Jones-Wagner ROM trained only up to `max_alpha` rad, at 14-22 m/s.
  fs::path SmallEnvelopeRom(double max_alpha) const {
    aero::RomFile rom = JonesWagnerRom(-0.4);
    rom.envelope.max_alpha = max_alpha;
    rom.envelope.velocity_min = 14.0;
    rom.envelope.velocity_max = 22.0;
    const fs::path path = tmp_ / "small.rom.json";
    aero::WriteRom(path, rom);
    return path;
  }
  static nlohmann::json Json(const fs::path& path) { return nlohmann::json::parse(ReadFile(path)); }
  fs::path rom_;
};

TEST_F(AeroRom, SimulateWithTheJonesWagnerRomIsTheTheodorsenRunAndNamesTheRom) {
  const fs::path with_rom = tmp_ / "rom", with_jw = tmp_ / "jw";
  const std::vector<std::string> common = {
      "simulate", "models/nata.toml", "--alpha0", "0.2", "--t-end", "12", "--no-plots"};
  std::vector<std::string> a = common, b = common;
  a.insert(a.end(), {"--aero", "rom:" + rom_.string(), "--out", with_rom.string()});
  b.insert(b.end(), {"--aero", "theodorsen", "--out", with_jw.string()});
  const Result ra = Run(a), rb = Run(b);
  ASSERT_EQ(ra.code, 0) << ra.err;
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_FALSE(Contains(ra.err, "warning")) << ra.err;  // Inside the (wide) envelope.
  EXPECT_PRED2(Contains, ra.out, "rom:" + rom_.string() + " aero");
  const nlohmann::json ja = Json(with_rom / "summary.json"), jb = Json(with_jw / "summary.json");
  EXPECT_EQ(ja["case"]["aero_model"], "rom:" + rom_.string());
  EXPECT_TRUE(ja.contains("rom_envelope"));
  EXPECT_TRUE(ja["rom_envelope"].is_null());
  EXPECT_TRUE(jb["rom_envelope"].is_null());
  ASSERT_EQ(ja["verdict"], "LCO");
  ASSERT_EQ(jb["verdict"], "LCO");
  // The same motion in other states: the case's tolerances (rtol 1e-8) bound the difference.
  for (const char* key : {"pitch_amplitude_rad", "plunge_amplitude_m", "frequency_hz"}) {
    EXPECT_NEAR(ja[key].get<double>() / jb[key].get<double>(), 1.0, 1e-5) << key;
  }
  ExpectNoTemporaries(with_rom);
}

TEST_F(AeroRom, ACaseFileNamesItsRomRelativeToItsOwnFolder) {
  fs::create_directories(tmp_ / "cases");
  aero::WriteRom(tmp_ / "cases" / "local.rom.json", JonesWagnerRom(-0.4));
  std::string text = ReadFile(fs::path(LCOKIT_SOURCE_DIR) / "models" / "nata.toml");
  const std::string line = "model = \"quasi-steady\"";
  text.replace(text.find(line), line.size(), "model = \"rom:local.rom.json\"");
  const fs::path case_file = Write("cases/case.toml", text), out = tmp_ / "out";
  const Result r =
      Run({"simulate", case_file.string(), "--t-end", "2", "--no-plots", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Json(out / "summary.json")["case"]["aero_model"],
            "rom:" + (tmp_ / "cases" / "local.rom.json").string());
}

TEST_F(AeroRom, AnOutsideRunSaysSoOnStderrAndInItsSummary) {
  const fs::path rom = SmallEnvelopeRom(0.05), out = tmp_ / "out";
  const Result r = Run({"simulate", "models/nata.toml", "--aero", "rom:" + rom.string(), "--alpha0",
                        "0.2", "--t-end", "12", "--no-plots", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> lines;  // The warnings (stderr also has the progress line).
  for (const auto& line : Lines(r.err))
    if (Contains(line, "lco: ")) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind(
                "lco: warning: the run left the envelope of the ROM rom:" + rom.string() + ": ", 0),
            0u)
      << lines[0];
  EXPECT_PRED2(Contains, lines[0], "above the trained 0.05 rad");
  const nlohmann::json j = Json(out / "summary.json");
  ASSERT_TRUE(j["rom_envelope"].is_string()) << j["rom_envelope"];
  EXPECT_PRED2(Contains, j["rom_envelope"].get<std::string>(), "pitch amplitude");
  EXPECT_PRED2(Contains, lines[0], j["rom_envelope"].get<std::string>());
  // lco scan: per velocity in scan.json, one line for all.
  const fs::path scan = tmp_ / "scan";
  const Result s = Run({"scan", "models/nata.toml", "--aero", "rom:" + rom.string(), "--from", "12",
                        "--to", "18", "--step", "6", "--alpha0", "0.2", "--t-end", "4", "--jobs",
                        "1", "--no-plots", "--out", scan.string()});
  ASSERT_EQ(s.code, 0) << s.err;
  int warnings = 0;
  for (const auto& line : Lines(s.err)) warnings += Contains(line, "lco: warning: ") ? 1 : 0;
  EXPECT_EQ(warnings, 1) << s.err;
  EXPECT_PRED2(Contains, s.err,
               "2 of 2 velocities left the envelope of the ROM rom:" + rom.string());
  EXPECT_PRED2(Contains, s.err, "the first at U = 12 m/s");
  const nlohmann::json points = Json(scan / "scan.json")["points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_PRED2(Contains, points[0]["rom_envelope"].get<std::string>(),
               "velocity 12 m/s outside the trained 14-22 m/s");
  EXPECT_EQ(points[0]["case"]["aero_model"], "rom:" + rom.string());
}

TEST_F(AeroRom, BadRomsAreOneLineAndExitTwo) {
  const fs::path out = tmp_ / "out";
  auto simulate = [&](const std::string& aero) {
    return Run(
        {"simulate", "models/nata.toml", "--aero", aero, "--t-end", "1", "--out", out.string()});
  };
  ExpectRejected(simulate("rom:"), {"--aero", "needs a model file"}, out);
  ExpectRejected(simulate("rom:/nonexistent"), {"--aero", "no ROM file /nonexistent"}, out);
  aero::WriteRom(tmp_ / "other.rom.json", JonesWagnerRom(-0.3));
  ExpectRejected(simulate("rom:" + (tmp_ / "other.rom.json").string()),
                 {"--aero", "a = -0.3", "a = -0.4"}, out);
  nlohmann::json j = Json(rom_);
  j["linear"]["d"] = {{1.0, 2.0, 3.0}};
  std::ofstream(tmp_ / "bad.rom.json") << j.dump();
  ExpectRejected(simulate("rom:" + (tmp_ / "bad.rom.json").string()),
                 {"--aero", "bad.rom.json: linear.d", "2 x 3"}, out);
  // Through --set, lco branch, lco info and lco couple --model.
  ExpectRejected(Run({"simulate", "models/nata.toml", "--set", "aero.model=rom:/nonexistent",
                      "--out", out.string()}),
                 {"--set aero.model", "no ROM file"}, out);
  ExpectRejected(Run({"branch", "models/nata.toml", "--from", "15", "--to", "20", "--aero",
                      "rom:", "--out", out.string()}),
                 {"--aero", "needs a model file"}, out);
  ExpectRejected(Run({"info", "models/nata.toml", "--aero", "rom:/nonexistent"}),
                 {"--aero", "no ROM file"}, out);
  ExpectRejected(Run({"couple", "models/nata.toml", "--model", "rom:/nonexistent", "--t-end", "0.1",
                      "--out", out.string()}),
                 {"--model", "no ROM file"}, out);
}

TEST_F(AeroRom, BranchMarksTheCyclesOutsideTheEnvelope) {
  // The Jones-Wagner branch of NATA on 15-20 m/s has pitch amplitudes 0.10-0.15 rad: trained up to
  // 0.12 rad, some of its cycles are inside and some outside.
  const fs::path rom = SmallEnvelopeRom(0.12), out = tmp_ / "branch";
  const Result r = Run({"branch", "models/nata.toml", "--aero", "rom:" + rom.string(), "--from",
                        "15", "--to", "20", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_PRED2(Contains, r.out, "rom:" + rom.string() + " aero");
  const nlohmann::json j = Json(out / "branch.json");
  EXPECT_EQ(j["aero_model"], "rom:" + rom.string());
  ASSERT_FALSE(j["branches"].empty());
  int inside = 0, outside = 0;
  for (const auto& branch : j["branches"]) {
    for (const auto& p : branch["points"]) {
      ASSERT_TRUE(p.contains("outside_envelope")) << p;
      // The largest |alpha| of the cycle: |mean| + half peak-to-peak.
      const double reach =
          std::abs(p["pitch_mean_rad"].get<double>()) + p["pitch_amplitude_rad"].get<double>();
      if (p["outside_envelope"].is_null()) {
        ++inside;
        EXPECT_LE(reach, 0.12 * (1.0 + 1e-9)) << p;
      } else {
        ++outside;
        EXPECT_PRED2(Contains, p["outside_envelope"].get<std::string>(),
                     "above the trained 0.12 rad");
        EXPECT_GT(reach, 0.12) << p;
      }
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
  EXPECT_EQ(j["rom"]["points_outside_envelope"], outside);
  EXPECT_EQ(j["rom"]["cycle_points"], inside + outside);
  // One line on stderr (besides a plot warning if gnuplot is missing).
  EXPECT_PRED2(Contains, r.err,
               "lco: warning: " + std::to_string(outside) + " of " +
                   std::to_string(inside + outside) + " cycle points are outside the envelope");
  // The plot data marks them (column 6), the plot keys them.
  int marked = 0;
  for (const auto& line : Lines(ReadFile(out / "branch_plot.dat"))) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    std::vector<double> v;
    for (double x; cells >> x;) v.push_back(x);
    ASSERT_EQ(v.size(), 6u) << line;
    marked += v[5] == 1.0 ? 1 : 0;
  }
  EXPECT_GE(marked, outside);
  if (!Contains(r.err, "gnuplot")) {
    EXPECT_TRUE(fs::exists(out / "bifurcation.png"));
  }
  // Without a ROM: every mark null, no rom summary.
  const fs::path plain = tmp_ / "plain";
  ASSERT_EQ(Run({"branch", "models/nata.toml", "--aero", "theodorsen", "--from", "15", "--to", "20",
                 "--no-plots", "--out", plain.string()})
                .code,
            0);
  const nlohmann::json k = Json(plain / "branch.json");
  EXPECT_TRUE(k["rom"].is_null());
  for (const auto& branch : k["branches"])
    for (const auto& p : branch["points"]) EXPECT_TRUE(p["outside_envelope"].is_null());
}

TEST_F(AeroRom, CoupleCouplesTheRomAsAFlowModule) {
  const fs::path with_rom = tmp_ / "rom", with_jw = tmp_ / "jw";
  const std::vector<std::string> common = {
      "couple", "models/nata.toml", "--velocity", "18",        "--h0", "0", "--alpha0",
      "0.2",    "--t-end",          "1",          "--no-plots"};
  std::vector<std::string> a = common, b = common;
  a.insert(a.end(), {"--model", "rom:" + rom_.string(), "--out", with_rom.string()});
  b.insert(b.end(), {"--model", "theodorsen", "--out", with_jw.string()});
  const Result ra = Run(a), rb = Run(b);
  ASSERT_EQ(ra.code, 0) << ra.err;
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_PRED2(Contains, ra.err, "flow rom:" + rom_.string() + " (identified ROM)");
  const nlohmann::json j = Json(with_rom / "summary.json");
  EXPECT_EQ(j["case"]["aero_model"], "rom:" + rom_.string());
  EXPECT_EQ(j["coupling"]["flow"], "rom:" + rom_.string() + " (identified ROM)");
  EXPECT_EQ(j["coupling"]["steps_not_converged"], 0);
  EXPECT_TRUE(j["rom_envelope"].is_null());
  // The same coupled motion as with the theodorsen module (both converged to 1e-6 each step).
  const std::vector<std::string> ha = Lines(ReadFile(with_rom / "history.csv")),
                                 hb = Lines(ReadFile(with_jw / "history.csv"));
  ASSERT_EQ(ha.size(), hb.size());
  auto alpha = [](const std::string& row) {
    return std::stod(row.substr(row.find(',', row.find(',') + 1) + 1));
  };
  double worst = 0.0;
  for (std::size_t k = 1; k < ha.size(); ++k)
    worst = std::max(worst, std::abs(alpha(ha[k]) - alpha(hb[k])));
  EXPECT_LT(worst, 1e-5) << "largest pitch difference, rad";
}

TEST_F(AeroRom, InfoAndKeysShowTheRom) {
  const Result r = Run({"info", "models/nata.toml", "--aero", "rom:" + rom_.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string& o = r.out;
  EXPECT_PRED2(Contains, o, "rom (aero.model = rom:" + rom_.string() + ")");
  EXPECT_PRED2(Contains, o, "linear, order 2 (lag poles 0.0455, 0.3; 4 states)");
  EXPECT_PRED2(Contains, o, "static lift slope");
  EXPECT_PRED2(Contains, o, "b = 0.1064 m, a = -0.4");
  EXPECT_PRED2(Contains, o, "envelope");
  EXPECT_PRED2(Contains, o, "|alpha| <= 1 rad");
  bool row = false;
  for (const auto& line : Lines(o))
    row = row || (Contains(line, "aero.model") && Contains(line, "rom:" + rom_.string()));
  EXPECT_TRUE(row) << o;
  const Result k = Run({"keys"});
  ASSERT_EQ(k.code, 0);
  EXPECT_PRED2(Contains, k.out, "quasi-steady | theodorsen | none | rom:FILE");
}

}  // namespace
