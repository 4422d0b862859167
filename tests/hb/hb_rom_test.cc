// The bifurcation study (harmonic balance and continuation) with a ROM as the aerodynamic model
// (aero.model = rom:FILE) against time marching with the same ROM: at a velocity on the stable LCO
// branch, the study's cycle and the settled marched LCO agree in amplitude and frequency. The
// ROMs are hand-built (tests/aero/jones_wagner_rom.h): Jones-Wagner Theodorsen exactly, and the
// same with a separation lag and phi^3, phi^5 load terms.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "../aero/jones_wagner_rom.h"
#include "lcokit/config/case.h"
#include "lcokit/hb/bifurcation_study.h"
#include "lcokit/march/simulate.h"

namespace lcokit {
namespace {

namespace fs = std::filesystem;

class HbWithRom : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "lcokit_hbrom_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

TEST_P(HbWithRom, StudyCycleAgreesWithTheMarchedLco) {
  const bool nonlinear = GetParam();
  const fs::path rom = dir_ / "model.rom.json";
  aero::WriteRom(rom, nonlinear ? testing::NonlinearRom(-0.4) : testing::JonesWagnerRom(-0.4));
  // Viscous damping only (smooth: harmonic balance converges fast, as in hb_nata_test).
  const config::Case c =
      config::LoadCase(std::string(LCOKIT_SOURCE_DIR) + "/models/nata.toml",
                       {config::Override::Word("aero.model", "rom:" + rom.string(), "test"),
                        config::Override::Word("simulation.damping", "viscous", "test")});
  ASSERT_TRUE(c.aero.uses_rom());
  const coupling::VelocityFamily family(config::MakeSystem(c));
  hb::BifurcationStudyOptions o;
  o.from = 16.0;
  o.to = 20.0;
  o.harmonics = 9;
  const hb::BifurcationSummary s = hb::RunBifurcationStudy(family, o);
  ASSERT_TRUE(s.failure.empty()) << s.failure;
  ASSERT_FALSE(s.branches.empty());
  // The stable cycle nearest 18.5 m/s.
  const hb::CyclePoint* best = nullptr;
  for (const auto& b : s.branches)
    for (const auto& p : b.points)
      if (p.floquet.stable &&
          (best == nullptr || std::abs(p.lambda - 18.5) < std::abs(best->lambda - 18.5)))
        best = &p;
  ASSERT_NE(best, nullptr) << "no stable cycle";
  ASSERT_NEAR(best->lambda, 18.5, 0.5);
  // March the same ROM at that velocity from a release in the LCO's basin until it settles.
  const coupling::AeroelasticSystem system = family.MemberAt(best->lambda);
  march::IntegratorOptions io;
  io.relative_tolerance = 1e-10;
  io.absolute_tolerance = 1e-12;
  const march::SimulationResult r =
      march::Simulate(system, system.ReleaseState(0.0, 0.2), 40.0, io);
  ASSERT_EQ(r.lco.verdict, march::Verdict::kLco) << r.lco.message;
  // 9 harmonics against a settled march at rtol 1e-10: they agree to 2.4e-7 (measured, both
  // ROMs); 1e-5 in amplitude and 1e-6 in frequency leave a margin of 40.
  EXPECT_NEAR(best->amplitude[1] / r.lco.pitch_amplitude, 1.0, 1e-5)
      << best->amplitude[1] << " vs " << r.lco.pitch_amplitude << " rad";
  EXPECT_NEAR(best->amplitude[0] / r.lco.plunge_amplitude, 1.0, 1e-5)
      << best->amplitude[0] << " vs " << r.lco.plunge_amplitude << " m";
  EXPECT_NEAR(best->omega / (2.0 * M_PI) / r.lco.frequency_hz, 1.0, 1e-6)
      << best->omega / (2.0 * M_PI) << " vs " << r.lco.frequency_hz << " Hz";
}

INSTANTIATE_TEST_SUITE_P(Roms, HbWithRom, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Nonlinear" : "JonesWagner"; });

}  // namespace
}  // namespace lcokit
