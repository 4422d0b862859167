// lco rom fit | validate | info through the binary: the files of a fit, the JSON of info, the
// exit codes (0; 1 for a model that misses its pass marks; 2 for bad input, one line).
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace lcokit::testing {
namespace {

class RomCli : public LcoBinaryTest {
 protected:
  // A small Jones-Wagner campaign (analytic records: well under a second).
  fs::path Campaign() {
    const fs::path plan = Write("plan.toml", "[campaign]\nname = \"jw\"\ncase = \"" + std::string(LCOKIT_SOURCE_DIR) +
                                                 "/models/nata.toml\"\nvelocities = [14.0, 22.0]\nmodels = [\"theodorsen\"]\n"
                                                 "[[design]]\nname = \"both\"\nsignal = \"multisine\"\ndof = \"both\"\n"
                                                 "pitch_amplitude = 0.2\nplunge_amplitude = 0.03\ncycles = 3.0\n"
                                                 "[[design]]\nname = \"held\"\nrole = \"validation\"\nsignal = \"multisine\"\n"
                                                 "dof = \"both\"\npitch_amplitude = 0.15\nplunge_amplitude = 0.02\n"
                                                 "cycles = 3.0\nvelocities = [18.0]\n");
    const Result r = Run({"train", "run", plan.string(), "--no-plots", "--out", (tmp_ / "jw").string()});
    EXPECT_EQ(r.code, 0) << r.err;
    return tmp_ / "jw";
  }
};

TEST_F(RomCli, FitWritesTheModelAndInfoAndValidateReadIt) {
  const fs::path campaign = Campaign();
  const fs::path out = tmp_ / "fit";
  const Result fit = Run({"rom", "fit", campaign.string(), "--order", "2", "--no-plots", "--out", out.string()});
  ASSERT_EQ(fit.code, 0) << fit.err << fit.out;
  EXPECT_PRED2(Contains, fit.out, "held-out records PASS");
  for (const char* f : {"model.rom.json", "fit.json", "frequency_response.csv", "residual_spectra.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  ExpectNoTemporaries(out);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "fit.json"));
  EXPECT_EQ(j["order"], 2);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_TRUE(j["validation"]["passed"].get<bool>());
  // Three records: two trained, the campaign's validation record held out.
  ASSERT_EQ(j["records"].size(), 3u);
  EXPECT_EQ(j["records"][2]["role"], "holdout");

  const Result info = Run({"rom", "info", (out / "model.rom.json").string(), "--k", "0.1,0.2", "--json"});
  ASSERT_EQ(info.code, 0) << info.err;
  const nlohmann::json i = nlohmann::json::parse(info.out);
  ASSERT_EQ(i["frequency_response"].size(), 2u);
  for (const char* key : {"k", "cl_pitch_gain_per_rad", "cl_pitch_phase_deg", "cm_pitch_gain_per_rad",
                          "cm_pitch_phase_deg", "cl_plunge_gain", "cl_plunge_phase_deg"})
    EXPECT_TRUE(i["frequency_response"][0].contains(key)) << key;
  EXPECT_NEAR(i["static_lift_slope_per_rad"].get<double>(), 2.0 * M_PI, 1e-3);
  EXPECT_EQ(i["poles"].size(), 2u);
  // Theodorsen at k = 0.1 (Jones): the lift lags the pitch by a few degrees.
  EXPECT_LT(i["frequency_response"][0]["cl_pitch_phase_deg"].get<double>(), 0.0);

  const Result val = Run({"rom", "validate", (out / "model.rom.json").string(), campaign.string(), "--no-plots",
                          "--out", (tmp_ / "val").string()});
  ASSERT_EQ(val.code, 0) << val.err;
  const nlohmann::json v = nlohmann::json::parse(ReadFile(tmp_ / "val" / "validation.json"));
  EXPECT_TRUE(v["passed"].get<bool>());
  EXPECT_EQ(v["records"].size(), 3u);
  EXPECT_LT(v["records"][0]["nrmse_cl"].get<double>(), 1e-3);

  // Pass marks it cannot meet: exit 1, the files written, the summary says so.
  const Result strict = Run({"rom", "validate", (out / "model.rom.json").string(), campaign.string(), "--no-plots",
                             "--max-nrmse-cl", "1e-12", "--out", (tmp_ / "val2").string()});
  EXPECT_EQ(strict.code, 1) << strict.err;
  EXPECT_PRED2(Contains, strict.out, "FAIL");
  EXPECT_FALSE(nlohmann::json::parse(ReadFile(tmp_ / "val2" / "validation.json"))["passed"].get<bool>());
}

TEST_F(RomCli, BadInputIsOneLineAndExitTwo) {
  const fs::path campaign = Campaign();
  const fs::path out = tmp_ / "never";
  ExpectRejected(Run({"rom", "fit", campaign.string(), "--structure", "cubic", "--out", out.string()}),
                 {"--structure", "cubic"}, out);
  ExpectRejected(Run({"rom", "fit", campaign.string(), "--order", "two", "--out", out.string()}), {"--order"}, out);
  ExpectRejected(Run({"rom", "fit", (tmp_ / "nowhere").string(), "--out", out.string()}), {"nowhere"}, out);
  // A record of another elastic axis among the training records.
  const fs::path rec = campaign / "records" / "both_U14_theodorsen";
  fs::copy(rec, tmp_ / "other", fs::copy_options::recursive);
  std::string manifest = ReadFile(tmp_ / "other" / "dataset.json");
  const std::string from = "\"elastic_axis_semichords\": -0.4";
  ASSERT_NE(manifest.find(from), std::string::npos);
  manifest.replace(manifest.find(from), from.size(), "\"elastic_axis_semichords\": -0.3");
  Write("other/dataset.json", manifest);
  ExpectRejected(Run({"rom", "fit", rec.string(), (tmp_ / "other").string(), "--out", out.string()}),
                 {"elastic axis"}, out);
  // Too short for the order: the record's first 600 samples (order 8: 46 parameters, 920 samples).
  fs::copy(rec, tmp_ / "short", fs::copy_options::recursive);
  {
    std::istringstream rows(ReadFile(rec / "loads.csv"));
    std::string line, kept;
    for (int n = 0; n < 601 && std::getline(rows, line); ++n) kept += line + "\n";
    Write("short/loads.csv", kept);
    std::string m = ReadFile(tmp_ / "short" / "dataset.json");
    const std::string samples = "\"samples\": 1176";
    ASSERT_NE(m.find(samples), std::string::npos);
    m.replace(m.find(samples), samples.size(), "\"samples\": 600");
    Write("short/dataset.json", m);
  }
  ExpectRejected(Run({"rom", "fit", (tmp_ / "short").string(), "--order", "8", "--out", out.string()}), {"too few"},
                 out);
  // A ROM file edited into nonsense.
  const fs::path bad = Write("bad.rom.json", "{\"kind\": \"lcokit-rom\", \"format\": 1, \"structure\": \"linear\"}");
  ExpectRejected(Run({"rom", "info", bad.string()}), {"bad.rom.json", "section"}, out);
  ExpectRejected(Run({"rom", "validate", bad.string(), campaign.string(), "--out", out.string()}), {"bad.rom.json"}, out);
}

}  // namespace
}  // namespace lcokit::testing
