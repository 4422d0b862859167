// The ROM fit recovers what was planted: a linear state-space model from its own noisy output, a
// nonlinear term, and the Jones-Wagner model from records an independent integrator (CVODE)
// made; every fitted model is stable; bad input is one InputError.
#include "lcokit/rom/rom_fit.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "lcokit/config/case.h"
#include "lcokit/core/error.h"
#include "lcokit/rom/excitation.h"
#include "lcokit/rom/import.h"
#include "lcokit/rom/training_run.h"

namespace lcokit::rom {
namespace {

namespace fs = std::filesystem;
using aero::RomParameters;
using aero::RomStructure;

const std::string kCase = std::string(LCOKIT_SOURCE_DIR) + "/models/nata.toml";

config::Case NataCase(const std::string& aero, double velocity) {
  return config::LoadCase(kCase, {config::Override::Word("aero.model", aero, "test"),
                                  config::Override::Number("flow.velocity", velocity, "test")});
}

// A both-channel multisine of the NATA band at `velocity`, sampled at the RANS runs' step.
std::shared_ptr<const ExcitationDesign> Design(const config::Case& c, double pitch, double plunge, SignalType type,
                                               unsigned seed = 1) {
  ExcitationOptions o = ExcitationDefaultsOf(c);
  o.signal = type;
  o.dof = Dof::kBoth;
  o.k_min = 0.04;
  o.k_max = 0.45;
  o.pitch_amplitude = pitch;
  o.plunge_amplitude = plunge;
  o.cycles = 3.0;
  o.seed = seed;
  return DesignExcitation(o);
}

constexpr double kDt = 0.00406438809;

// A dataset of `design` whose loads come from the planted model `p` (plus added mass) with
// Gaussian noise of `noise` times each output's RMS.
Dataset PlantedRecord(const RomParameters& p, const config::Case& c, const ExcitationDesign& design, double noise,
                      unsigned seed) {
  Dataset d;
  d.dir = fmt::format("planted_U{:g}_{}", c.flow.velocity, seed);
  DatasetManifest& m = d.manifest;
  m.flow_model = "planted";
  m.velocity = c.flow.velocity;
  m.density = c.flow.density;
  m.kinematic_viscosity = c.flow.kinematic_viscosity;
  m.semichord = c.structure.semichord;
  m.elastic_axis = c.structure.elastic_axis;
  m.reynolds = m.velocity * 2.0 * m.semichord / m.kinematic_viscosity;
  m.time_step = kDt;
  m.signal = design.Description();
  DatasetRecord& r = d.record;
  const MotionTable motion = Sample(design, design.duration(), 1.0 / kDt);
  r.t = motion.t;
  r.h = motion.h;
  r.alpha = motion.alpha;
  r.hdot = motion.hdot;
  r.alphadot = motion.alphadot;
  r.hddot = motion.hddot;
  r.alphaddot = motion.alphaddot;
  for (double t : r.t) r.s.push_back(m.velocity * t / m.semichord);
  r.cd.assign(r.t.size(), 0.0);
  const std::vector<double> zero(r.size(), 0.0);
  const aero::ReducedRecord red = aero::ReduceRecord(r.alpha, r.hdot, r.alphadot, r.hddot, r.alphaddot, zero, zero,
                                                     m.velocity, kDt, m.semichord, m.elastic_axis);
  std::vector<double> cl, cm;
  aero::SimulateReduced(p, m.elastic_axis, red, &cl, &cm);
  double rcl = 0.0, rcm = 0.0;
  for (std::size_t k = 0; k < cl.size(); ++k) {
    cl[k] += red.cl_added[k];
    cm[k] += red.cm_added[k];
    rcl += cl[k] * cl[k] / cl.size();
    rcm += cm[k] * cm[k] / cm.size();
  }
  std::mt19937 gen(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t k = 0; k < cl.size(); ++k) {
    r.cl.push_back(cl[k] + noise * std::sqrt(rcl) * g(gen));
    r.cm.push_back(cm[k] + noise * std::sqrt(rcm) * g(gen));
  }
  m.samples = static_cast<int>(r.size());
  return d;
}

RomParameters PlantedLinear() {
  RomParameters p;
  p.structure = RomStructure::kLinear;
  p.lambda = {0.07, 0.5};
  p.d << 2.5, 2.0, 2.8, 0.4, 0.3, -0.6;
  p.c.resize(2);
  p.c[0] << 1.2, 1.5, 0.4, 0.15, 0.2, 0.05;
  p.c[1] << 1.7, 1.9, 1.1, 0.25, 0.3, 0.12;
  p.cl_poly = p.cm_poly = {0.0, 0.0};
  p.cl_used = p.cm_used = {false, false};
  return aero::ConvertFormat1(p);  // Written with pitch-rate lags; the model's own form.
}

double FrequencyResponseError(const RomParameters& fitted, const RomParameters& truth, double a, bool jones) {
  double worst = 0.0;
  for (double k = 0.04; k <= 0.45 + 1e-9; k += 0.01) {
    const aero::FrequencyPoint f = aero::FrequencyResponse(fitted, a, k);
    const aero::FrequencyPoint t = jones ? aero::TheodorsenFrequencyResponse(a, k, true) : aero::FrequencyResponse(truth, a, k);
    worst = std::max({worst, std::abs(f.cl_pitch - t.cl_pitch) / std::abs(t.cl_pitch),
                      std::abs(f.cm_pitch - t.cm_pitch) / std::abs(t.cm_pitch),
                      std::abs(f.cl_plunge - t.cl_plunge) / std::abs(t.cl_plunge),
                      std::abs(f.cm_plunge - t.cm_plunge) / std::abs(t.cm_plunge)});
  }
  return worst;
}

TEST(RomFit, PlantedLinearModelIsRecoveredFromItsNoisyOutput) {
  const RomParameters truth = PlantedLinear();
  std::vector<Dataset> train;
  for (double u : {14.0, 22.0}) {
    const config::Case c = NataCase("theodorsen", u);
    train.push_back(PlantedRecord(truth, c, *Design(c, 0.2, 0.03, SignalType::kMultisine), 0.005, 7 + u));
  }
  RomFitOptions o;
  o.order = 2;
  const RomFitSummary s = FitRom(train, {}, o);
  EXPECT_TRUE(s.converged) << s.message << " " << s.iterations;
  const RomParameters& p = s.rom.parameters;
  ASSERT_EQ(p.order(), 2);
  std::vector<double> l = p.lambda;
  std::sort(l.begin(), l.end());
  EXPECT_NEAR(l[0], 0.07, 0.005 * 0.07);
  EXPECT_NEAR(l[1], 0.5, 0.005 * 0.5);
  // 0.5 % noise on about 1800 samples: the response to 0.2 %.
  const double a = train[0].manifest.elastic_axis;
  EXPECT_LT(FrequencyResponseError(p, truth, a, false), 2e-3);
  // The fit reaches the noise: NRMSE about 0.5 % of the RMS.
  for (const RecordError& e : s.records) EXPECT_LT(e.nrmse_cl, 0.01) << e.name;
  // The covariance is there and the poles' standard errors are small but not zero.
  ASSERT_EQ(s.rom.covariance.rows(), static_cast<int>(p.Pack().size()));
  EXPECT_GT(s.rom.covariance(0, 0), 0.0);
  EXPECT_LT(std::sqrt(s.rom.covariance(0, 0)), 0.05);
}

TEST(RomFit, PlantedNonlinearTermIsRecoveredAndChosen) {
  RomParameters truth = PlantedLinear();
  truth.structure = RomStructure::kNonlinear;
  truth.lambda_phi = 0.3;
  truth.lambda_phi_cm = 0.8;  // The moment's separation lags the downwash less.
  truth.cl_poly = {-9.0, 0.0};
  truth.cm_poly = {0.6, 0.0};
  truth.cl_used = {true, false};
  truth.cm_used = {true, false};
  std::vector<Dataset> train, hold;
  for (double u : {14.0, 22.0}) {
    const config::Case c = NataCase("theodorsen", u);
    train.push_back(PlantedRecord(truth, c, *Design(c, 0.25, 0.03, SignalType::kMultisine), 0.002, 3 + u));
  }
  const config::Case c18 = NataCase("theodorsen", 18.0);
  // Held out: another velocity and amplitude, in the band (an aprbs has content beyond k 0.45,
  // where nothing was fitted).
  hold.push_back(PlantedRecord(truth, c18, *Design(c18, 0.15, 0.02, SignalType::kMultisine), 0.002, 11));
  RomFitOptions o;
  o.structure = RomStructure::kNonlinear;
  o.order = 2;
  const RomFitSummary s = FitRom(train, hold, o);
  EXPECT_TRUE(s.converged) << s.message;
  const RomParameters& p = s.rom.parameters;
  ASSERT_EQ(p.structure, RomStructure::kNonlinear);
  EXPECT_EQ(s.rom.metrics.value("terms", ""), "cl: phi^3; cm: phi^3");
  EXPECT_NEAR(p.lambda_phi, 0.3, 0.02 * 0.3);
  EXPECT_NEAR(p.lambda_phi_cm, 0.8, 0.05 * 0.8);
  EXPECT_NEAR(p.cl_poly[0], -9.0, 0.02 * 9.0);
  EXPECT_NEAR(p.cm_poly[0], 0.6, 0.03 * 0.6);
  for (const RecordError& e : s.records) EXPECT_LT(e.nrmse_cl, 0.005) << e.name;
  // The linear model cannot: it is a candidate of the table with a larger error.
  ASSERT_FALSE(s.candidates.empty());
  EXPECT_EQ(s.candidates[0].terms, "linear");
  EXPECT_GT(s.candidates[0].train_nrmse_cl, 3.0 * s.records[0].nrmse_cl);
}

// Records of the Jones-Wagner model made by CVODE (rom/training_run.h), the ground truth.
Dataset JonesWagnerRecord(double velocity, double pitch, double plunge, SignalType type) {
  const config::Case c = NataCase("theodorsen", velocity);
  auto design = Design(c, pitch, plunge, type);
  TrainingRunOptions o;
  o.model = "theodorsen";
  o.motion = design;
  o.duration = design->duration();
  o.dt = kDt;
  o.signal = design->Description();
  const TrainingRunSummary t = RunTrainingRecord(c, o);
  EXPECT_EQ(t.status, TrainingRunSummary::Status::kComplete);
  Dataset d;
  d.dir = fmt::format("jones_U{:g}", velocity);
  d.manifest = t.manifest;
  d.record = t.record;
  return d;
}

TEST(RomFit, JonesWagnerRecordsGiveTheJonesWagnerFrequencyResponse) {
  std::vector<Dataset> train = {JonesWagnerRecord(14.0, 0.2, 0.03, SignalType::kMultisine),
                                JonesWagnerRecord(22.0, 0.2, 0.03, SignalType::kMultisine)};
  RomFitOptions o;
  o.order = 2;
  const RomFitSummary s = FitRom(train, {}, o);
  EXPECT_TRUE(s.converged) << s.message;
  const double a = train[0].manifest.elastic_axis;
  // Within 0.1 % over the trained band (the ground truth).
  EXPECT_LT(FrequencyResponseError(s.rom.parameters, {}, a, true), 1e-3);
  std::vector<double> l = s.rom.parameters.lambda;
  std::sort(l.begin(), l.end());
  EXPECT_NEAR(l[0], aero::kJonesEps1, 0.01 * aero::kJonesEps1);
  EXPECT_NEAR(l[1], aero::kJonesEps2, 0.01 * aero::kJonesEps2);
  EXPECT_NEAR(aero::StaticLiftSlope(s.rom.parameters), 2.0 * M_PI, 1e-3 * 2.0 * M_PI);
}

TEST(RomFit, AutomaticOrderIsStableAndChosenOnHeldOutRecords) {
  std::vector<Dataset> train = {JonesWagnerRecord(14.0, 0.2, 0.03, SignalType::kMultisine),
                                JonesWagnerRecord(22.0, 0.2, 0.03, SignalType::kMultisine)};
  // Held out in the trained band (an aprbs's smoothed steps reach k ~ 1, beyond it).
  std::vector<Dataset> hold = {JonesWagnerRecord(18.0, 0.15, 0.02, SignalType::kMultisine)};
  RomFitOptions o;
  o.max_order = 3;
  const RomFitSummary s = FitRom(train, hold, o);
  EXPECT_EQ(s.selection, "held-out records");
  ASSERT_EQ(s.candidates.size(), 3u);
  int chosen = 0;
  for (const RomCandidate& c : s.candidates) chosen += c.chosen;
  EXPECT_EQ(chosen, 1);
  // Jones-Wagner has two lags: the first order is worse on the held-out record, and the third
  // buys nothing (the smallest within 2 % is taken).
  EXPECT_GT(s.candidates[0].holdout_nrmse_cl, 2.0 * s.candidates[1].holdout_nrmse_cl);
  EXPECT_EQ(s.rom.parameters.order(), 2);
  // Stability by construction: every pole of every candidate positive (the model's poles are
  // -lambda), and the model file's own check passes.
  for (double l : s.rom.parameters.lambda) EXPECT_GT(l, 0.0);
  EXPECT_EQ(s.rom.parameters.Problem(), "");
  for (const RecordError& e : s.records) EXPECT_LT(e.nrmse_cl, 1e-4) << e.name;
}

TEST(RomFit, ARecordWithoutADesignedBandDoesNotWidenTheEnvelopesBand) {
  const Dataset forced = JonesWagnerRecord(18.0, 0.2, 0.03, SignalType::kMultisine);
  ASSERT_TRUE(forced.manifest.signal.contains("band"));
  const double k_max = forced.manifest.signal["band"]["k_max"].get<double>();
  Dataset free = forced;  // As a coupled run's record: no designed band.
  free.manifest.signal = {{"type", "coupled run"}};
  RomFitOptions o;
  o.order = 2;
  EXPECT_EQ(FitRom({forced, free}, {}, o).rom.envelope.k_max, k_max);
  // Alone, it claims its Nyquist frequency: nothing better is known.
  const Dataset& m = free;
  const double nyquist = M_PI / (m.manifest.velocity * m.manifest.time_step / m.manifest.semichord);
  EXPECT_NEAR(FitRom({free}, {}, o).rom.envelope.k_max, nyquist, 1e-12 * nyquist);
}

TEST(RomFit, AnImportedRecordFitsThroughTheSamePath) {
  // The Jones-Wagner record written as another solver's CSV (degrees, millimetres, its own
  // column names, no rates) and imported.
  const Dataset jw = JonesWagnerRecord(18.0, 0.2, 0.03, SignalType::kMultisine);
  std::string csv = "time,aoa_deg,heave_mm,CL,CD,CM\n";
  for (std::size_t k = 0; k < jw.record.size(); ++k)
    csv += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g},0,{:.12g}\n", jw.record.t[k], jw.record.alpha[k] * 180.0 / M_PI,
                       jw.record.h[k] * 1000.0, jw.record.cl[k], jw.record.cm[k]);
  ImportOptions io;
  io.format = ImportFormat::kCsv;
  io.file = "other_solver.csv";
  io.flow = {jw.manifest.velocity, jw.manifest.density, jw.manifest.kinematic_viscosity, jw.manifest.semichord};
  io.elastic_axis = jw.manifest.elastic_axis;
  io.columns = ParseColumnMapping("t_s=time,alpha_deg=aoa_deg,h_mm=heave_mm,cl=CL,cd=CD,cm=CM");
  io.flow_model = "theodorsen";
  const ImportedDataset im = ImportRecordFromText(io, csv, "");
  Dataset d{"imported", im.manifest, im.record};
  RomFitOptions o;
  o.order = 2;
  const RomFitSummary s = FitRom({d}, {}, o);
  EXPECT_TRUE(s.converged);
  // The rates are central differences of the samples: their error at k = 0.45 (omega dt = 0.31
  // at 18 m/s) is (omega dt)^2 / 6 = 1.6 %, so the response is recovered within 2 %, not 0.1 %,
  // and the error is largest at the top of the band.
  const double a = d.manifest.elastic_axis;
  EXPECT_LT(FrequencyResponseError(s.rom.parameters, {}, a, true), 0.02);
  const aero::FrequencyPoint low = aero::FrequencyResponse(s.rom.parameters, a, 0.05);
  const aero::FrequencyPoint jones = aero::TheodorsenFrequencyResponse(a, 0.05, true);
  EXPECT_LT(std::abs(low.cl_pitch - jones.cl_pitch) / std::abs(jones.cl_pitch), 2e-3);
}

TEST(RomFit, BadInputIsOneInputError) {
  const RomParameters truth = PlantedLinear();
  const config::Case c = NataCase("theodorsen", 18.0);
  const auto design = Design(c, 0.2, 0.03, SignalType::kMultisine);
  const Dataset good = PlantedRecord(truth, c, *design, 0.0, 1);
  RomFitOptions o;
  o.order = 2;
  // Another semichord.
  Dataset other = good;
  other.manifest.semichord *= 1.1;
  EXPECT_THROW(FitRom({good, other}, {}, o), InputError);
  // Another moment reference (elastic axis).
  other = good;
  other.manifest.elastic_axis = -0.3;
  EXPECT_THROW(FitRom({good}, {other}, o), InputError);
  // Mixed flow models without the flag, and with it.
  other = good;
  other.manifest.flow_model = "sa";
  EXPECT_THROW(FitRom({good, other}, {}, o), InputError);
  // Too short for the order: 200 samples for an order-4 model.
  Dataset shorter = good;
  for (auto* v : {&shorter.record.t, &shorter.record.s, &shorter.record.h, &shorter.record.alpha, &shorter.record.hdot,
                  &shorter.record.alphadot, &shorter.record.hddot, &shorter.record.alphaddot, &shorter.record.cl,
                  &shorter.record.cd, &shorter.record.cm})
    v->resize(200);
  o.order = 4;
  try {
    FitRom({shorter}, {}, o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
  }
  o.order = 9;
  EXPECT_THROW(FitRom({good}, {}, o), InputError);
  EXPECT_THROW(FitRom({}, {}, RomFitOptions{}), InputError);
}

TEST(RomFit, AFitThatDoesNotConvergeSaysSo) {
  const config::Case c = NataCase("theodorsen", 18.0);
  const Dataset d = PlantedRecord(PlantedLinear(), c, *Design(c, 0.2, 0.03, SignalType::kMultisine), 0.01, 2);
  RomFitOptions o;
  o.order = 2;
  // No tolerance can be met: Ceres stops at the iteration limit.
  o.tolerance = 0.0;
  o.max_iterations = 3;
  const RomFitSummary s = FitRom({d}, {}, o);
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(s.message.empty());
  EXPECT_FALSE(s.rom.metrics.value("converged", true));
}

TEST(RomValidate, PredictionOfItsOwnModelsRecordIsExactAndAnotherSectionIsRefused) {
  const config::Case c = NataCase("theodorsen", 18.0);
  const RomParameters truth = PlantedLinear();
  const Dataset d = PlantedRecord(truth, c, *Design(c, 0.2, 0.03, SignalType::kMultisine), 0.0, 1);
  aero::RomFile rom;
  rom.parameters = truth;
  rom.section = {d.manifest.semichord, d.manifest.elastic_axis, "planted"};
  rom.envelope.max_alpha = 0.1;  // Smaller than the record's 0.2 rad.
  rom.envelope.max_plunge = 1.0;
  rom.envelope.k_min = 0.01;
  rom.envelope.k_max = 1.0;
  rom.envelope.velocity_min = 10.0;
  rom.envelope.velocity_max = 30.0;
  const RomPrediction p = PredictRecord(rom, d);
  EXPECT_LT(p.nrmse_cl, 1e-12);
  EXPECT_LT(p.nrmse_cm, 1e-12);
  EXPECT_NE(p.envelope.find("pitch amplitude"), std::string::npos) << p.envelope;
  EXPECT_GE(p.worst_t1, p.worst_t0);
  Dataset other = d;
  other.manifest.elastic_axis = 0.0;
  EXPECT_THROW(PredictRecord(rom, other), InputError);
}

TEST(MeasuredResponse, MultisineLinesGiveTheModelsFrequencyResponse) {
  // A pitch-only multisine of the planted model: the DFT at its lines is the model's response
  // (the record's last period is periodic to the decay of the slowest lag).
  const config::Case c = NataCase("theodorsen", 18.0);
  ExcitationOptions eo = ExcitationDefaultsOf(c);
  eo.dof = Dof::kPitch;
  eo.k_min = 0.04;
  eo.k_max = 0.45;
  eo.cycles = 3.0;
  const auto design = DesignExcitation(eo);
  const Dataset d = PlantedRecord(PlantedLinear(), c, *design, 0.0, 1);
  bool pitch = false;
  const std::vector<MeasuredResponse> m = MeasuredFrequencyResponse(d, &pitch);
  ASSERT_TRUE(pitch);
  ASSERT_GT(m.size(), 10u);
  for (const MeasuredResponse& r : m) {
    const aero::FrequencyPoint f = aero::FrequencyResponse(PlantedLinear(), d.manifest.elastic_axis, r.k);
    EXPECT_LT(std::abs(r.cl - f.cl_pitch) / std::abs(f.cl_pitch), 0.02) << "k = " << r.k;
  }
}

}  // namespace
}  // namespace lcokit::rom
