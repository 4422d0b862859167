// Time marching with the ROM as the aerodynamic model: the ROM that is exactly Jones-Wagner
// Theodorsen (tests/aero/jones_wagner_rom.h) gives the Jones-Wagner model's response. The two
// systems have different states (6 per-input lags against 2 downwash lags) but the same motion:
// their h and alpha histories agree to the integrators' error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "../aero/jones_wagner_rom.h"
#include "../structure/nata_table1.h"
#include "lcokit/aero/rom_model.h"
#include "lcokit/aero/theodorsen.h"
#include "lcokit/coupling/aeroelastic_system.h"
#include "lcokit/march/simulate.h"

namespace lcokit {
namespace {

aero::SectionFlow NataSection(const structure::Parameters& p) {
  return aero::SectionFlow{p.semichord, p.elastic_axis, p.span, fixtures::kNataDensity, 2.0 * M_PI};
}

march::SimulationResult Release(std::shared_ptr<const aero::AeroModel> model, double u) {
  const structure::Parameters p = fixtures::NataTable1();
  const coupling::AeroelasticSystem system(structure::NataStructure(p), std::move(model), u);
  march::IntegratorOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-12;
  return march::Simulate(system, system.ReleaseState(0.0, 0.2), 20.0, o);
}

TEST(RomMarching, JonesWagnerRomReproducesTheJonesWagnerModel) {
  const structure::Parameters p = fixtures::NataTable1();
  const aero::SectionFlow s = NataSection(p);
  const double u = 18.0;
  const march::SimulationResult jw = Release(std::make_shared<aero::JonesWagnerTheodorsen>(s), u);
  const march::SimulationResult rom =
      Release(std::make_shared<aero::RomAeroModel>(
                  testing::JonesWagnerRom(p.elastic_axis, p.semichord), s, "rom:jw"),
              u);
  ASSERT_TRUE(jw.integration.ok()) << jw.integration.message;
  ASSERT_TRUE(rom.integration.ok()) << rom.integration.message;
  ASSERT_EQ(jw.history.size(), rom.history.size());
  ASSERT_EQ(jw.lco.verdict, march::Verdict::kLco) << jw.lco.message;
  ASSERT_EQ(rom.lco.verdict, march::Verdict::kLco) << rom.lco.message;
  // Two error-controlled integrations at rtol 1e-10 over 20 s (~2e4 steps) of an LCO of 0.13 rad,
  // 0.017 m: their global errors are ~1e-7 of the amplitude; 1e-6 bounds them.
  double dh = 0.0, dalpha = 0.0, h_max = 0.0, alpha_max = 0.0;
  for (std::size_t k = 0; k < jw.history.size(); ++k) {
    EXPECT_EQ(jw.history.t[k], rom.history.t[k]);
    dh = std::max(dh, std::abs(jw.history.h[k] - rom.history.h[k]));
    dalpha = std::max(dalpha, std::abs(jw.history.alpha[k] - rom.history.alpha[k]));
    h_max = std::max(h_max, std::abs(rom.history.h[k]));
    alpha_max = std::max(alpha_max, std::abs(rom.history.alpha[k]));
  }
  // The record's peaks (what the ROM's envelope judges a response without an LCO by).
  EXPECT_EQ(rom.lco.pitch_peak, alpha_max);
  EXPECT_GE(rom.lco.pitch_peak, 0.2);  // The release.
  EXPECT_EQ(rom.lco.plunge_peak, h_max);
  EXPECT_LT(dh, 1e-6 * h_max) << "largest plunge difference " << dh << " m";
  EXPECT_LT(dalpha, 1e-6 * alpha_max) << "largest pitch difference " << dalpha << " rad";
  // The loads too (the added mass is potential flow in both).
  double dl = 0.0, l_max = 0.0;
  for (std::size_t k = 0; k < jw.history.size(); ++k) {
    dl = std::max(dl, std::abs(jw.history.lift[k] - rom.history.lift[k]));
    l_max = std::max(l_max, std::abs(jw.history.lift[k]));
  }
  EXPECT_LT(dl, 1e-5 * l_max);
  EXPECT_NEAR(rom.lco.pitch_amplitude / jw.lco.pitch_amplitude, 1.0, 1e-6);
  EXPECT_NEAR(rom.lco.plunge_amplitude / jw.lco.plunge_amplitude, 1.0, 1e-6);
  EXPECT_NEAR(rom.lco.frequency_hz / jw.lco.frequency_hz, 1.0, 1e-6);
}

}  // namespace
}  // namespace lcokit
