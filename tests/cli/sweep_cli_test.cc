// lco sweep | sweep export | sweep status through the binary: a grid sweep's points are the single
// commands' results; a sweep killed half way and rerun ends with the store of an uninterrupted
// one, with threads and under mpirun; another spec into the same folder is refused.
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace lcokit::testing {
namespace {

// mpirun as root needs these (the CI container runs as root); --oversubscribe for two ranks on
// any machine.
const char* kMpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
                      "mpirun -q -np 2 --oversubscribe";

class SweepCli : public LcoBinaryTest {
 protected:
  // Quasi-steady releases at 18 m/s over a grid of friction moments and sampled plunge damping.
  fs::path Spec(const std::string& name, int samples = 3) {
    return Write(name, "[sweep]\ncase = \"" + std::string(LCOKIT_SOURCE_DIR) +
                           "/models/nata.toml\"\nanalysis = \"simulate\"\nsamples = " + std::to_string(samples) +
                           "\nseed = 5\n[analysis]\naero = \"quasi-steady\"\nvelocity = 18.0\nalpha0 = 0.2\nh0 = 0.0\n"
                           "t-end = 6.0\n[[factor]]\nkey = \"structure.friction_moment\"\nvalues = [0.0, 3.0]\n"
                           "[[factor]]\nkey = \"structure.plunge_damping\"\ndistribution = \"normal\"\nmean = 27.43\n"
                           "std = 2.0\n[[requirement]]\nname = \"small\"\noutput = \"pitch_amplitude_rad\"\nmax = 0.15\n");
  }
  std::string Export(const fs::path& dir, const std::string& format = "csv") {
    const Result r = Run({"sweep", "export", dir.string(), "--format", format});
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out;
  }
};

TEST_F(SweepCli, AGridPointIsTheSingleCommandsResult) {
  const fs::path spec = Spec("s.toml", 0);
  const Result r = Run({"sweep", spec.string(), "--jobs", "2", "--no-plots", "--out", (tmp_ / "sw").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_PRED2(Contains, r.out, "2 done, 0 failed, 0 skipped, 0 remaining of 2 points");
  for (const char* f : {"sweep.db", "summary.json", "report.html"}) EXPECT_TRUE(fs::exists(tmp_ / "sw" / f)) << f;
  ExpectNoTemporaries(tmp_ / "sw");
  const nlohmann::json rows = nlohmann::json::parse(Export(tmp_ / "sw", "json"));
  ASSERT_EQ(rows.size(), 2u);
  const Result single = Run({"simulate", std::string(LCOKIT_SOURCE_DIR) + "/models/nata.toml", "--aero", "quasi-steady",
                             "--velocity", "18", "--alpha0", "0.2", "--h0", "0", "--t-end", "6", "--set",
                             "structure.friction_moment=3", "--no-plots", "--out", (tmp_ / "single").string()});
  ASSERT_EQ(single.code, 0) << single.err;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(tmp_ / "single" / "summary.json"));
  ASSERT_EQ(s["verdict"], "LCO");
  EXPECT_EQ(rows[1]["structure.friction_moment"], 3.0);
  EXPECT_EQ(rows[1]["verdict"], "LCO");
  for (const char* key : {"pitch_amplitude_rad", "plunge_amplitude_m", "frequency_hz", "growth_per_cycle"})
    EXPECT_EQ(rows[1][key].get<double>(), s[key].get<double>()) << key;
  const Result status = Run({"sweep", "status", (tmp_ / "sw").string()});
  EXPECT_EQ(status.code, 0) << status.err;
  EXPECT_PRED2(Contains, status.out, "2 done, 0 failed, 0 skipped, 0 remaining of 2 points");
}

TEST_F(SweepCli, ACouplePointIsLcoCouplesRun) {
  // The coupled scheme with the analytic Jones-Wagner flow module (fast): as lco couple runs it.
  const fs::path spec = Write("c.toml", "[sweep]\ncase = \"" + std::string(LCOKIT_SOURCE_DIR) +
                                            "/models/nata.toml\"\nanalysis = \"couple\"\n[analysis]\n"
                                            "model = \"theodorsen\"\nvelocity = 20.0\nalpha0 = 0.2\nh0 = 0.0\nt-end = 8.0\n"
                                            "[[factor]]\nkey = \"structure.friction_moment\"\nvalues = [0.0]\n");
  const Result r = Run({"sweep", spec.string(), "--no-plots", "--out", (tmp_ / "sw").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(Export(tmp_ / "sw", "json"));
  const Result single = Run({"couple", std::string(LCOKIT_SOURCE_DIR) + "/models/nata.toml", "--model", "theodorsen",
                             "--velocity", "20", "--alpha0", "0.2", "--h0", "0", "--t-end", "8", "--set",
                             "structure.friction_moment=0", "--no-plots", "--out", (tmp_ / "single").string()});
  ASSERT_EQ(single.code, 0) << single.err;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(tmp_ / "single" / "summary.json"));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["verdict"], s["verdict"]);
  ASSERT_EQ(s["verdict"], "LCO");  // Jones-Wagner at 20 m/s settles within 8 s.
  for (const char* key : {"pitch_amplitude_rad", "plunge_amplitude_m", "frequency_hz", "growth_per_cycle"})
    EXPECT_EQ(rows[0][key].get<double>(), s[key].get<double>()) << key;
}

TEST_F(SweepCli, AKilledSweepRerunEndsAsAnUninterruptedOneWithThreadsAndMpi) {
  const fs::path spec = Spec("s.toml");
  const Result whole = Run({"sweep", spec.string(), "--jobs", "2", "--no-plots", "--out", (tmp_ / "whole").string()});
  ASSERT_EQ(whole.code, 0) << whole.err;
  const std::string expected = Export(tmp_ / "whole");
  EXPECT_EQ(Lines(expected).size(), 7u);  // Header and 6 points.

  // Killed after 2 stored points (as kill -9: no report, nothing flushed), then rerun.
  const fs::path killed = tmp_ / "killed";
  const Result dead = Run({"sweep", spec.string(), "--jobs", "2", "--no-plots", "--die-after-points", "2", "--out",
                           killed.string()});
  EXPECT_EQ(dead.code, 137) << dead.err;
  EXPECT_FALSE(fs::exists(killed / "summary.json"));
  const Result status = Run({"sweep", "status", killed.string()});
  EXPECT_PRED2(Contains, status.out, "2 done, 0 failed, 0 skipped, 4 remaining of 6 points");
  const Result again = Run({"sweep", spec.string(), "--jobs", "1", "--no-plots", "--out", killed.string()});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_PRED2(Contains, again.err, "holds 2 points of this spec: resuming");
  EXPECT_EQ(Export(killed), expected);

  // The same under MPI: two ranks, rank 0 killed after 3 points (mpirun ends the other), then
  // resumed with --resume under mpirun.
  const fs::path mpi = tmp_ / "mpi";
  const Result mpi_dead = Run({"sweep", spec.string(), "--no-plots", "--die-after-points", "3", "--out", mpi.string()},
                              kMpirun);
  EXPECT_NE(mpi_dead.code, 0);
  const Result mpi_status = Run({"sweep", "status", mpi.string()});
  EXPECT_PRED2(Contains, mpi_status.out, "3 done, 0 failed, 0 skipped, 3 remaining of 6 points");
  const Result mpi_again = Run({"sweep", spec.string(), "--resume", "--no-plots", "--out", mpi.string()}, kMpirun);
  ASSERT_EQ(mpi_again.code, 0) << mpi_again.err << mpi_again.out;
  EXPECT_EQ(Export(mpi), expected);
}

TEST_F(SweepCli, AnotherSpecIntoTheSameFolderAndBadInputAreOneLineAndExit2) {
  const fs::path spec = Spec("s.toml", 1);
  ASSERT_EQ(Run({"sweep", spec.string(), "--no-plots", "--out", (tmp_ / "sw").string()}).code, 0);
  const fs::path other = Spec("s.toml", 2);  // The same file, changed.
  const Result r = Run({"sweep", other.string(), "--no-plots", "--out", (tmp_ / "sw").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_PRED2(Contains, r.err, "holds a sweep of another spec (spec:");
  EXPECT_EQ(Lines(Export(tmp_ / "sw")).size(), 3u);  // Untouched: the first spec's 2 points.

  ExpectRejected(Run({"sweep", (tmp_ / "none.toml").string(), "--out", (tmp_ / "a").string()}), {"none.toml"},
                 tmp_ / "a");
  ExpectRejected(Run({"sweep", "export", (tmp_ / "nothing").string()}), {"no sweep store"}, tmp_ / "nothing");
  ExpectRejected(Run({"sweep", "export", (tmp_ / "sw").string(), "--format", "xlsx"}), {"--format", "xlsx"}, tmp_ / "b");
  const fs::path bad = Write("bad.toml", "[sweep]\ncase = \"" + std::string(LCOKIT_SOURCE_DIR) +
                                             "/models/nata.toml\"\nanalysis = \"simulate\"\n[[factor]]\n"
                                             "key = \"structure.plunge_damping\"\ndistribution = \"normal\"\n"
                                             "mean = 27.0\nstd = 0.0\n");
  ExpectRejected(Run({"sweep", bad.string(), "--out", (tmp_ / "c").string()}), {"bad.toml:factor[1].std", "0 must be > 0"},
                 tmp_ / "c");
  ExpectRejected(Run({"sweep", bad.string(), "--out", (tmp_ / "d").string()}, kMpirun), {"bad.toml:factor[1].std"},
                 tmp_ / "d");
}

}  // namespace
}  // namespace lcokit::testing
