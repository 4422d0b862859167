// lco spot-check through the binary, with the analytic Jones-Wagner flow: the files, a check
// killed half way and resumed ends as an uninterrupted one, bad input is one line and exit 2.
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace lcokit::testing {
namespace {

class SpotCheckCli : public LcoBinaryTest {
 protected:
  fs::path Branch() {
    const fs::path b = tmp_ / "branch";
    const Result r = Run({"branch", "models/nata.toml", "--from", "10", "--to", "24", "--aero", "theodorsen",
                          "--no-plots", "--out", b.string()});
    EXPECT_EQ(r.code, 0) << r.err;
    return b;
  }
  static nlohmann::json Measured(const fs::path& check) {
    return nlohmann::json::parse(ReadFile(check / "check.json"))["measured"];
  }
};

TEST_F(SpotCheckCli, AKilledCheckResumedEndsAsAnUninterruptedOne) {
  const fs::path branch = Branch();
  const std::vector<std::string> args = {"spot-check", branch.string(), "--at", "18,20", "--model", "theodorsen",
                                         "--no-plots"};
  std::vector<std::string> whole = args;
  whole.insert(whole.end(), {"--add-to-training", (tmp_ / "training").string(), "--out", (tmp_ / "whole").string()});
  const Result w = Run(whole);
  ASSERT_EQ(w.code, 0) << w.err << w.out;
  EXPECT_PRED2(Contains, w.out, "2 of 2 checks agree with the prediction");
  for (const char* f : {"spot_checks.json", "spot_checks.csv", "at-18/history.csv", "at-18/summary.json",
                        "at-20/check.json"})
    EXPECT_TRUE(fs::exists(tmp_ / "whole" / f)) << f;
  // Each check's record as a training dataset (the format lco rom fit reads).
  const nlohmann::json m =
      nlohmann::json::parse(ReadFile(tmp_ / "training" / "spot-at-18_U18_theodorsen" / "dataset.json"));
  EXPECT_EQ(m["flow_model"], "theodorsen");
  EXPECT_EQ(m["velocity_m_s"], 18.0);
  EXPECT_GT(Lines(ReadFile(tmp_ / "training" / "spot-at-20_U20_theodorsen" / "loads.csv")).size(), 500u);

  std::vector<std::string> killed = args;
  killed.insert(killed.end(), {"--stop-after-step", "400", "--out", (tmp_ / "killed").string()});
  EXPECT_EQ(Run(killed).code, 3);
  EXPECT_FALSE(fs::exists(tmp_ / "killed" / "at-18" / "check.json"));
  EXPECT_TRUE(fs::exists(tmp_ / "killed" / "at-18" / "checkpoint.bin"));  // Resumed from it, not from the start.
  std::vector<std::string> resumed = args;
  resumed.insert(resumed.end(), {"--resume", "--out", (tmp_ / "killed").string()});
  const Result r = Run(resumed);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  for (const char* check : {"at-18", "at-20"})
    EXPECT_EQ(Measured(tmp_ / "killed" / check), Measured(tmp_ / "whole" / check)) << check;
}

TEST_F(SpotCheckCli, BadInputIsOneLineAndExit2) {
  ExpectRejected(Run({"spot-check", tmp_.string(), "--points", "fold", "--out", (tmp_ / "a").string()}),
                 {"no branch.json"}, tmp_ / "a");
  const fs::path branch = Branch();
  ExpectRejected(Run({"spot-check", branch.string(), "--at", "30", "--model", "theodorsen", "--out",
                      (tmp_ / "b").string()}),
                 {"--at", "outside the branch's range"}, tmp_ / "b");
  ExpectRejected(Run({"spot-check", branch.string(), "--out", (tmp_ / "c").string()}), {"no point asked"}, tmp_ / "c");
  // The unstable inner cycle at 18 m/s asked for: said why it cannot be checked, and what does.
  ExpectRejected(Run({"spot-check", branch.string(), "--at", "18", "--at-amplitude", "0.08", "--model", "theodorsen",
                      "--out", (tmp_ / "d").string()}),
                 {"is unstable: marching cannot confirm an unstable cycle", "--points fold"}, tmp_ / "d");
  // lco branch --spot-check: a misspelt point, or a bad --spot-at, before the branch is computed.
  ExpectRejected(Run({"branch", "models/nata.toml", "--aero", "theodorsen", "--from", "10", "--to", "24",
                      "--spot-check", "fold,maximum", "--out", (tmp_ / "e").string()}),
                 {"--spot-check", "\"maximum\""}, tmp_ / "e");
  ExpectRejected(Run({"branch", "models/nata.toml", "--aero", "theodorsen", "--from", "10", "--to", "24",
                      "--spot-at", "18,x", "--out", (tmp_ / "f").string()}),
                 {"--spot-at"}, tmp_ / "f");
}

}  // namespace
}  // namespace lcokit::testing
