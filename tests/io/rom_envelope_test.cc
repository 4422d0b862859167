// The envelope of the case's ROM against what a run reached (io/rom_envelope.h): a settled LCO
// is judged by its amplitudes (|mean| + half peak-to-peak), its reduced frequency and the
// velocity; a response without one by the largest |alpha| and |h|/b of its history; a cycle of a
// study by its amplitudes and frequency at the velocity of its parameter. Without a ROM nothing is
// outside.
#include "lcokit/io/rom_envelope.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "../aero/jones_wagner_rom.h"
#include "lcokit/config/case.h"

namespace lcokit::io {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class RomEnvelopeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "lcokit_envelope_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    aero::RomFile rom = testing::JonesWagnerRom(-0.4);
    rom.envelope.max_alpha = 0.1;    // rad
    rom.envelope.max_plunge = 0.15;  // h / b: 0.016 m
    rom.envelope.k_min = 0.05;
    rom.envelope.k_max = 0.2;
    rom.envelope.velocity_min = 14.0;
    rom.envelope.velocity_max = 22.0;
    aero::WriteRom(dir_ / "small.rom.json", rom);
    c_ = config::LoadCase(std::string(LCOKIT_SOURCE_DIR) + "/models/nata.toml",
                          {config::Override::Word(
                              "aero.model", "rom:" + (dir_ / "small.rom.json").string(), "test")});
    plain_ = config::LoadCase(std::string(LCOKIT_SOURCE_DIR) + "/models/nata.toml");
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
  config::Case c_, plain_;
};

// A settled LCO at 18 m/s with the given amplitudes, in a record that reaches further (the
// release: 0.5 rad, 0.05 m), which an LCO's judgement ignores.
march::SimulationResult Lco(double pitch, double pitch_mean, double plunge, double frequency_hz) {
  march::SimulationResult r;
  r.integration.termination = march::Termination::kCompleted;
  r.lco.verdict = march::Verdict::kLco;
  r.lco.pitch_amplitude = pitch;
  r.lco.pitch_mean = pitch_mean;
  r.lco.plunge_amplitude = plunge;
  r.lco.frequency_hz = frequency_hz;
  r.lco.pitch_peak = 0.5;
  r.lco.plunge_peak = 0.05;
  return r;
}

TEST_F(RomEnvelopeTest, ASettledLcoIsJudgedByItsAmplitudesFrequencyAndVelocity) {
  const double b = 0.1064, u = 18.0;
  // Inside: 0.09 rad, 0.01 m = 0.094 b, k = 2 pi 2.6 b / U = 0.0966.
  EXPECT_EQ(RomEnvelopeReason(c_, Lco(0.09, 0.0, 0.01, 2.6)), "");
  // The mean counts: 0.09 + 0.02 = 0.11 rad.
  const std::string pitch = RomEnvelopeReason(c_, Lco(0.09, -0.02, 0.01, 2.6));
  EXPECT_PRED2(Contains, pitch, "pitch amplitude 0.11 rad above the trained 0.1 rad");
  const std::string plunge = RomEnvelopeReason(c_, Lco(0.09, 0.0, 0.02, 2.6));
  EXPECT_PRED2(Contains, plunge, fmt::format("plunge amplitude {:.4g} b", 0.02 / b));
  // k = 2 pi 6 b / U = 0.223 > 0.2.
  const std::string fast = RomEnvelopeReason(c_, Lco(0.09, 0.0, 0.01, 6.0));
  EXPECT_PRED2(
      Contains, fast,
      fmt::format("reduced frequency {:.4g} outside the trained 0.05-0.2", 2 * M_PI * 6.0 * b / u));
  EXPECT_FALSE(Contains(fast, "pitch"));
  // Another velocity.
  config::Case at25 = c_;
  at25.flow.velocity = 25.0;
  EXPECT_PRED2(Contains, RomEnvelopeReason(at25, Lco(0.09, 0.0, 0.01, 3.6)),
               "velocity 25 m/s outside the trained 14-22 m/s");
  // The note names the ROM.
  const std::string note = RomEnvelopeNote(c_, Lco(0.09, -0.02, 0.01, 2.6));
  EXPECT_EQ(
      note.rfind("the run left the envelope of the ROM " + config::AeroModelLabel(c_) + ": ", 0),
      0u)
      << note;
  EXPECT_EQ(RomEnvelopeNote(c_, Lco(0.09, 0.0, 0.01, 2.6)), "");
}

TEST_F(RomEnvelopeTest, AResponseWithoutAnLcoIsJudgedByItsWholeHistory) {
  march::SimulationResult r = Lco(0.0, 0.0, 0.0, NAN);
  r.lco.verdict = march::Verdict::kDecaying;
  // The record's peaks (the release) at 0.5 rad and 0.05 m = 0.47 b; no frequency: k not judged.
  const std::string reason = RomEnvelopeReason(c_, r);
  EXPECT_PRED2(Contains, reason, "pitch amplitude 0.5 rad");
  EXPECT_PRED2(Contains, reason, "plunge amplitude 0.4699 b");
  EXPECT_FALSE(Contains(reason, "frequency")) << reason;
  r.lco.pitch_peak = 0.08;
  r.lco.plunge_peak = 0.01;
  EXPECT_EQ(RomEnvelopeReason(c_, r), "");
}

TEST_F(RomEnvelopeTest, ACycleIsJudgedAtTheVelocityOfItsParameter) {
  hb::CyclePoint p;
  p.lambda = 23.0;
  p.omega = 2.0 * M_PI * 2.8;  // k = 0.0814 at 23 m/s.
  p.amplitude = {0.01, 0.08, 0.1, 1.0};
  p.mean = {0.0, 0.0, 0.0, 0.0};
  EXPECT_PRED2(Contains, RomEnvelopeReason(c_, "flow.velocity", p), "velocity 23 m/s outside");
  // Over another parameter the velocity is the case's (18 m/s): inside.
  EXPECT_EQ(RomEnvelopeReason(c_, "structure.pitch_damping", p), "");
  hb::BifurcationSummary s;
  s.branches.resize(2);
  s.branches[0].points = {p, p};
  s.branches[0].points[0].lambda = 18.0;
  s.branches[1].points = {p};
  const auto reasons = RomEnvelopeReasons(c_, "flow.velocity", s);
  ASSERT_EQ(reasons.size(), 2u);
  ASSERT_EQ(reasons[0].size(), 2u);
  ASSERT_EQ(reasons[1].size(), 1u);
  EXPECT_EQ(reasons[0][0], "");
  EXPECT_NE(reasons[0][1], "");
  EXPECT_NE(reasons[1][0], "");
  const std::string note = RomEnvelopeNote(c_, "flow.velocity", s);
  EXPECT_EQ(note.rfind("2 of 3 cycle points are outside the envelope of the ROM " +
                           config::AeroModelLabel(c_),
                       0),
            0u)
      << note;
  EXPECT_PRED2(Contains, note, "the first at flow.velocity = 23: velocity 23 m/s");
  // Without a ROM nothing is outside.
  EXPECT_EQ(RomEnvelopeNote(plain_, "flow.velocity", s), "");
  for (const auto& branch : RomEnvelopeReasons(plain_, "flow.velocity", s))
    for (const auto& r : branch) EXPECT_EQ(r, "");
  EXPECT_EQ(RomEnvelopeReason(plain_, Lco(0.5, 0.0, 0.05, 9.0)), "");
}

}  // namespace
}  // namespace lcokit::io
