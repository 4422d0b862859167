// Import of other solvers' forced-motion output (rom/import.h) on small hand-made files
// (tests/rom/data): columns read by name, the moment transferred to the elastic axis and checked
// by hand, unit and sign conversions, resampling, the dataset round trip, and one-line errors.
#include "lcokit/rom/import.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "lcokit/core/error.h"

namespace lcokit::rom {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(LCOKIT_SOURCE_DIR) / "tests" / "rom" / "data";
constexpr double kPi = 3.14159265358979323846;
constexpr double kOmega = 2.0 * kPi * 10.0;   // Of motion.csv and history.csv.
constexpr double kB = 0.1064, kC = 2.0 * kB;  // The NATA section: b, c (m); a = -0.4: x_EA = 0.3 c.

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ImportOptions Nata(ImportFormat format, const std::string& file, const std::string& motion = "") {
  ImportOptions o;
  o.format = format;
  o.file = kData / file;
  if (!motion.empty()) o.motion_file = kData / motion;
  o.flow = {18.0, 1.225, 1.5e-5, kB};
  o.elastic_axis = -0.4;
  return o;
}

bool HasText(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines)
    if (l.find(part) != std::string::npos) return true;
  return false;
}
std::vector<std::string> Converted(const ImportedDataset& d) {
  return d.manifest.conventions["converted"].get<std::vector<std::string>>();
}

// The InputError of `f`, which must throw one.
template <typename F>
InputError ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "");
}

TEST(TransferMoment, LiftAtTheQuarterChordGivesPlusFivePercentOfClAtThirtyPercent) {
  // A lift of cl at c/4 with cm_c/4 = 0: about 0.3 c it lifts the nose by 0.05 c cl.
  for (double cl : {-0.7, 0.2, 1.3})
    EXPECT_NEAR(TransferMoment(0.0, 0.25, 0.3, cl, 0.0, 0.0), 0.05 * cl, 1e-15);
  // Pitched by alpha, the chord-normal force cl cos alpha + cd sin alpha acts at c/4.
  EXPECT_NEAR(TransferMoment(0.0, 0.25, 0.3, 1.0, 0.1, 0.2),
              0.05 * (std::cos(0.2) + 0.1 * std::sin(0.2)), 1e-15);
}

TEST(TransferMoment, AgreesWithTheCrossProductOfTheForceOnTheChord) {
  // Frame: x downstream, z up; nose-up moments are clockwise: M = -(r_x F_z - r_z F_x). A point
  // x chords aft of the leading edge of a chord pitched nose up by alpha is x (cos a, -sin a).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const double cl = 2 * u(rng), cd = 0.1 * u(rng), alpha = 0.4 * u(rng), cm = 0.1 * u(rng);
    const double x_from = 0.5 + 0.5 * u(rng), x_to = 0.5 + 0.5 * u(rng);
    const double rx = (x_from - x_to) * std::cos(alpha), rz = -(x_from - x_to) * std::sin(alpha);
    const double expected = cm - (rx * cl - rz * cd);  // F = (cd, cl) applied at x_from.
    EXPECT_NEAR(TransferMoment(cm, x_from, x_to, cl, cd, alpha), expected, 1e-14);
    const double dx = u(rng), dz = u(rng);
    EXPECT_NEAR(TransferMomentOffset(cm, dx, dz, cl, cd), cm - (dx * cl - dz * cd), 1e-14);
  }
}

TEST(ImportOpenFoam, CoefficientDatIsReadByNameAndTheMomentMovesFromCofRToTheElasticAxis) {
  const ImportedDataset d =
      ImportRecord(Nata(ImportFormat::kOpenFoam, "coefficient.dat", "motion.csv"));
  const DatasetRecord& r = d.record;
  ASSERT_EQ(r.size(), 10u);
  EXPECT_NEAR(d.manifest.time_step, 0.001, 1e-15);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t_solver = 0.001 * (k + 1);  // The file's times, from 0.001 s.
    EXPECT_NEAR(r.t[k], 0.001 * k, 1e-15) << k;
    EXPECT_NEAR(r.s[k], 18.0 * r.t[k] / kB, 1e-12) << k;
    // Cl, Cd are the 5th and 2nd columns (Cl(f) = 93, Cd(f) = 91 would be wrong).
    EXPECT_NEAR(r.cl[k], 0.5 + 0.1 * k, 1e-12) << k;
    EXPECT_NEAR(r.cd[k], 0.02 + 0.001 * k, 1e-12) << k;
    // The motion at the solver's times (rows of motion.csv: the Hermite interpolant is exact).
    EXPECT_NEAR(r.h[k], 0.01 * std::sin(kOmega * t_solver), 1e-11) << k;
    EXPECT_NEAR(r.alpha[k], 0.1 * std::sin(kOmega * t_solver), 1e-11) << k;
    EXPECT_NEAR(r.hdot[k], 0.01 * kOmega * std::cos(kOmega * t_solver), 1e-10) << k;
    // CmPitch about (0 0 -1) = liftDir x dragDir is nose up; CofR (0.0532 0 0) = c/4 fixed in
    // space, the elastic axis at 0.3 c and h below it: cm = -0.01 + 0.05 cl + (h / c) cd.
    EXPECT_NEAR(r.cm[k], -0.01 + 0.05 * r.cl[k] + r.h[k] / kC * r.cd[k], 1e-12) << k;
  }
  EXPECT_EQ(d.manifest.source, "openfoam");
  EXPECT_EQ(d.manifest.signal["type"], "imported");
  EXPECT_TRUE(HasText(Converted(d), "CmPitch kept")) << d.manifest.conventions.dump();
  EXPECT_TRUE(HasText(d.manifest.notes, "not rescaled"));
  EXPECT_TRUE(HasText(d.manifest.notes, "time shifted by -0.001 s"));
  EXPECT_TRUE(HasText(d.manifest.notes, "cubic Hermite"));
  EXPECT_FALSE(HasText(d.manifest.notes, "resampled"));
}

TEST(ImportOpenFoam, ForceCoeffsDatIsRescaledToLcokitsReferencesAndItsNoseDownCmNegated) {
  // magUInf 36 = 2 U, lRef 1 m, Aref 0.1 m^2 (depth Aref / lRef = 0.1 m): cl = 4 Cl / c, and
  // cm = -4 Cm / c^2 (pitchAxis +z with lift +y, drag +x is nose down); CofR at 0.3 c.
  const ImportedDataset d =
      ImportRecord(Nata(ImportFormat::kOpenFoam, "forceCoeffs.dat", "motion.csv"));
  const DatasetRecord& r = d.record;
  ASSERT_EQ(r.size(), 10u);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double force = 4.0 / kC, moment = 4.0 / (kC * kC);
    EXPECT_NEAR(r.cl[k], (0.03 + 0.001 * k) * force, 1e-12) << k;
    EXPECT_NEAR(r.cd[k], 0.001 * force, 1e-12) << k;
    EXPECT_NEAR(r.cm[k], -0.001 * (k + 1) * moment + r.h[k] / kC * r.cd[k], 1e-12) << k;
  }
  EXPECT_TRUE(HasText(Converted(d), "Cm negated"));
  EXPECT_TRUE(HasText(d.manifest.notes, "rescaled to lcokit's references"));
  EXPECT_TRUE(HasText(d.manifest.notes, "Aref / lRef"));
  // The forces said to act over 0.2 m instead: half the coefficients.
  ImportOptions o = Nata(ImportFormat::kOpenFoam, "forceCoeffs.dat", "motion.csv");
  o.depth = 0.2;
  const ImportedDataset half = ImportRecord(o);
  EXPECT_NEAR(half.record.cl[3], 0.5 * r.cl[3], 1e-12);
  EXPECT_TRUE(HasText(half.manifest.notes, "--depth"));
}

TEST(ImportSu2, HistoryCsvPlungeAsHOverBPitchPlusAoaAndTheLastInnerIteration) {
  const ImportedDataset d = ImportRecord(Nata(ImportFormat::kSu2, "history.csv"));
  const DatasetRecord& r = d.record;
  ASSERT_EQ(r.size(), 10u);  // 20 rows, two inner iterations per time step.
  const double aoa = 2.0 * kPi / 180.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = 0.001 * (k + 1);
    EXPECT_NEAR(r.cl[k], 0.2 + 0.05 * k, 1e-12) << k;        // Not the first inner row's 9.99.
    EXPECT_NEAR(r.cm[k], -(0.004 + 0.001 * k), 1e-12) << k;  // CMz is nose down.
    EXPECT_NEAR(r.h[k], 0.05 * std::sin(kOmega * t) * kB, 1e-11) << k;  // plunge = h / b.
    EXPECT_NEAR(r.alpha[k], 0.08 * std::sin(kOmega * t) + aoa, 1e-10) << k;
    // Central differences of 0.05 b sin(omega t) at omega dt = 0.063: error below 1e-3 m/s
    // (the amplitude of hdot is 0.33 m/s).
    EXPECT_NEAR(r.hdot[k], 0.05 * kB * kOmega * std::cos(kOmega * t), 1e-3) << k;
  }
  EXPECT_TRUE(HasText(d.manifest.notes, "10 rows of inner iterations dropped"));
  EXPECT_TRUE(HasText(d.manifest.notes, "central differences"));
  EXPECT_TRUE(HasText(d.manifest.notes, "about the elastic axis"));
  EXPECT_TRUE(HasText(Converted(d), "CMz negated"));
  EXPECT_TRUE(HasText(Converted(d), "plunge plunge(airfoil) as h / b"));
  EXPECT_TRUE(HasText(Converted(d), "alpha = pitch + AoA"));
}

TEST(ImportCsv, ColumnMappingWithMillisecondsMillimetresUpDegreesAndAQuarterChordMoment) {
  ImportOptions o = Nata(ImportFormat::kCsv, "tunnel.csv");
  o.columns =
      ParseColumnMapping("t_ms=time_ms, h_mm=-heave_mm, alpha_deg=aoa_deg, cl=CL, cd=CD, cm=CM_qc");
  o.moment_reference = 0.25;
  const ImportedDataset d = ImportRecord(o);
  const DatasetRecord& r = d.record;
  ASSERT_EQ(r.size(), 10u);
  EXPECT_NEAR(d.manifest.time_step, 0.002, 1e-15);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double s = std::sin(0.3 * k);
    EXPECT_NEAR(r.h[k], -5e-3 * s, 1e-11) << k;  // Heave up in mm: h down in m.
    const double alpha = (4.0 + 3.0 * s) * kPi / 180.0;
    EXPECT_NEAR(r.alpha[k], alpha, 1e-9) << k;
    EXPECT_NEAR(r.cl[k], 0.4 + 0.3 * s, 1e-8) << k;
    // cm_c/4 = 0: about 0.3 c, 0.05 (cl cos alpha + cd sin alpha).
    EXPECT_NEAR(r.cm[k], 0.05 * (r.cl[k] * std::cos(alpha) + r.cd[k] * std::sin(alpha)), 1e-9) << k;
  }
  EXPECT_TRUE(HasText(Converted(d), "heave_mm negated"));
  EXPECT_TRUE(HasText(Converted(d), "aoa_deg from deg to rad"));
  EXPECT_TRUE(HasText(Converted(d), "time_ms from ms to s"));
  EXPECT_TRUE(HasText(d.manifest.notes, "moment transferred from x = 0.25 c"));
}

TEST(ImportCsv, NonUniformTimesAreResampledToTheMedianStepAndTheNotesSaySo) {
  ImportOptions o = Nata(ImportFormat::kCsv, "nonuniform.csv");
  o.columns = ParseColumnMapping("t_s=t,h_m=h,alpha_rad=alpha,cl=cl,cd=cd,cm=cm");
  const ImportedDataset d = ImportRecord(o);
  const DatasetRecord& r = d.record;
  // Steps from 0.0005 to 0.0015 s, median 0.001 s over 0.01 s: 11 samples. Everything is linear
  // in t, so linear interpolation is exact, the rates constant and the accelerations zero.
  ASSERT_EQ(r.size(), 11u);
  EXPECT_NEAR(d.manifest.time_step, 0.001, 1e-15);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = 0.001 * k;
    EXPECT_NEAR(r.t[k], t, 1e-15) << k;
    EXPECT_NEAR(r.h[k], 0.002 + 0.5 * t, 1e-12) << k;
    EXPECT_NEAR(r.cl[k], 0.1 + 20.0 * t, 1e-12) << k;
    EXPECT_NEAR(r.cm[k], -0.002 + t, 1e-12) << k;
    EXPECT_NEAR(r.hdot[k], 0.5, 1e-8) << k;
    EXPECT_NEAR(r.alphadot[k], 3.0, 1e-8) << k;
    EXPECT_NEAR(r.hddot[k], 0.0, 1e-4) << k;
  }
  EXPECT_TRUE(HasText(d.manifest.notes, "resampled to uniform time"));
  EXPECT_TRUE(HasText(d.manifest.notes, "steps from 0.0005 to 0.0015 s"));
  EXPECT_TRUE(HasText(d.manifest.notes, "median step 0.001 s"));
}

TEST(ImportCsv, ColumnsNamedByTheirKeysNeedNoMappingAndTheDragMayBeAbsent) {
  // t_s, h_m, alpha_rad, cl, cm: lcokit's own names (as a coupled run's history converted by a
  // script), no cd.
  std::string text = "t_s,h_m,alpha_rad,cl,cm\n";
  for (int k = 0; k < 11; ++k) {
    const double t = 0.001 * k;
    text += fmt::format("{},{},{},{},{}\n", t, 0.002 + 0.5 * t, 0.01 + 3.0 * t, 0.1 + 20.0 * t, -0.002 + t);
  }
  const ImportedDataset d = ImportRecordFromText(Nata(ImportFormat::kCsv, "keys.csv"), text, "");
  const DatasetRecord& r = d.record;
  ASSERT_EQ(r.size(), 11u);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = 0.001 * k;
    EXPECT_NEAR(r.h[k], 0.002 + 0.5 * t, 1e-12) << k;
    EXPECT_NEAR(r.alpha[k], 0.01 + 3.0 * t, 1e-12) << k;
    EXPECT_NEAR(r.cl[k], 0.1 + 20.0 * t, 1e-12) << k;
    EXPECT_NEAR(r.cm[k], -0.002 + t, 1e-12) << k;
    EXPECT_EQ(r.cd[k], 0.0) << k;
  }
  EXPECT_TRUE(HasText(d.manifest.notes, "no drag column: cd = 0"));
  // A mapping still wins over a column of the key's name.
  ImportOptions o = Nata(ImportFormat::kCsv, "keys.csv");
  o.columns = ParseColumnMapping("cl=cm");
  EXPECT_NEAR(ImportRecordFromText(o, text, "").record.cl[10], -0.002 + 0.01, 1e-12);
}

TEST(ImportDataset, ReadDatasetOfWriteDatasetGivesBackTheImport) {
  const ImportedDataset d = ImportRecord(Nata(ImportFormat::kSu2, "history.csv"));
  const fs::path dir =
      fs::temp_directory_path() / ("lcokit_import_roundtrip_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteDataset(dir, d.manifest, d.record);
  const Dataset back = ReadDataset(dir);
  fs::remove_all(dir);
  const DatasetRecord &a = d.record, &b = back.record;
  ASSERT_EQ(b.size(), a.size());
  const std::vector<double> DatasetRecord::*columns[] = {
      &DatasetRecord::s,         &DatasetRecord::h,        &DatasetRecord::alpha,
      &DatasetRecord::hdot,      &DatasetRecord::alphadot, &DatasetRecord::hddot,
      &DatasetRecord::alphaddot, &DatasetRecord::cl,       &DatasetRecord::cd,
      &DatasetRecord::cm};
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(b.t[k], a.t[k]) << k;  // Written exactly.
    for (auto c : columns)
      EXPECT_NEAR((b.*c)[k], (a.*c)[k], 1e-9 * std::max(1.0, std::abs((a.*c)[k]))) << k;
  }
  const DatasetManifest &m = d.manifest, &n = back.manifest;
  EXPECT_EQ(n.source, "su2");
  EXPECT_EQ(n.source_file, m.source_file);
  EXPECT_EQ(n.flow_model, "unknown");
  EXPECT_EQ(n.lcokit_version, m.lcokit_version);
  EXPECT_EQ(n.notes, m.notes);
  EXPECT_EQ(n.conventions, m.conventions);
  EXPECT_EQ(n.signal, m.signal);
  EXPECT_EQ(n.samples, 10);
  EXPECT_DOUBLE_EQ(n.velocity, 18.0);
  EXPECT_DOUBLE_EQ(n.semichord, kB);
  EXPECT_DOUBLE_EQ(n.elastic_axis, -0.4);
  EXPECT_NEAR(n.reynolds, 18.0 * kC / 1.5e-5, 1e-6);
  EXPECT_NEAR(n.time_step, m.time_step, 1e-15);
}

TEST(ImportDataset, AFineStepOverALongRecordRoundTrips) {
  // Steps of 1/7000 s over 4.3 s: at 10 significant digits t_s would look non-uniform (up to
  // 7e-6 of the step) to ReadDataset's 1e-6 check; loads.csv writes t_s exactly.
  std::string text = "t,h,alpha,cl,cd,cm\n";
  for (int k = 0; k <= 30000; ++k) {
    const double t = k / 7000.0;
    text += fmt::format("{},{},{},0.5,0.01,0\n", t, 0.01 * std::sin(t), 0.1 * std::sin(t));
  }
  ImportOptions o = Nata(ImportFormat::kCsv, "fine.csv");
  o.columns = ParseColumnMapping("t_s=t,h_m=h,alpha_rad=alpha,cl=cl,cd=cd,cm=cm");
  const ImportedDataset d = ImportRecordFromText(o, text, "");
  ASSERT_EQ(d.record.size(), 30001u);
  EXPECT_FALSE(HasText(d.manifest.notes, "resampled"));
  const fs::path dir =
      fs::temp_directory_path() / ("lcokit_import_fine_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteDataset(dir, d.manifest, d.record);
  const Dataset back = ReadDataset(dir);
  fs::remove_all(dir);
  ASSERT_EQ(back.record.size(), 30001u);
  EXPECT_EQ(back.record.t.back(), d.record.t.back());
}

// Bad input: an InputError whose one-line message names the file and line (or the flag) and
// the column.
void ExpectOneLine(const InputError& e) {
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
}

TEST(ImportErrors, AMissingColumnIsNamedWithTheFileAndHeaderLine) {
  std::string text = ReadFile(kData / "history.csv");
  text.replace(text.find("\"CMz\""), 5, "\"CMy\"");
  const InputError e =
      ErrorOf([&] { ImportRecordFromText(Nata(ImportFormat::kSu2, "history.csv"), text, ""); });
  EXPECT_EQ(e.where(), (kData / "history.csv").string() + ":1");
  EXPECT_NE(e.complaint().find("no column \"CMz\" for the moment (cm)"), std::string::npos)
      << e.what();
  EXPECT_NE(e.complaint().find("--columns cm=NAME"), std::string::npos) << e.what();
  ExpectOneLine(e);
  // A csv without a mapping of the moment (and no column named cm) names the key to give.
  ImportOptions o = Nata(ImportFormat::kCsv, "nonuniform.csv");
  o.columns = ParseColumnMapping("t_s=t,h_m=h,alpha_rad=alpha,cl=cl,cd=cd");
  std::string renamed = ReadFile(kData / "nonuniform.csv");
  renamed.replace(renamed.find(",cm"), 3, ",moment");
  const InputError csv = ErrorOf([&] { ImportRecordFromText(o, renamed, ""); });
  EXPECT_EQ(csv.where(), "--columns");
  EXPECT_NE(csv.complaint().find("--columns cm=COLUMN"), std::string::npos) << csv.what();
}

TEST(ImportErrors, ANanIsNamedWithItsLineAndColumn) {
  std::string text = ReadFile(kData / "coefficient.dat");
  const std::size_t row = text.find("0.004 ");  // Line 17: header lines 1-13, then 0.001 ...
  const std::size_t cl = text.find("0.8 ", row);
  text.replace(cl, 3, "nan");
  const InputError e = ErrorOf([&] {
    ImportRecordFromText(Nata(ImportFormat::kOpenFoam, "coefficient.dat", "motion.csv"), text,
                         ReadFile(kData / "motion.csv"));
  });
  EXPECT_EQ(e.where(), (kData / "coefficient.dat").string() + ":17");
  EXPECT_EQ(e.complaint(), "column \"Cl\" = \"nan\" is not finite");
  ExpectOneLine(e);
}

TEST(ImportErrors, ATimeThatDoesNotIncreaseIsNamedWithItsLine) {
  std::string text = ReadFile(kData / "forceCoeffs.dat");
  text.replace(text.find("0.005 "), 5, "0.004");  // Line 14 repeats line 13's time.
  const InputError e = ErrorOf([&] {
    ImportRecordFromText(Nata(ImportFormat::kOpenFoam, "forceCoeffs.dat", "motion.csv"), text,
                         ReadFile(kData / "motion.csv"));
  });
  EXPECT_EQ(e.where(), (kData / "forceCoeffs.dat").string() + ":14");
  EXPECT_NE(e.complaint().find("Time = 0.004 does not increase"), std::string::npos) << e.what();
  ExpectOneLine(e);
}

TEST(ImportErrors, OpenFoamWithoutAMotionNamesTheFlag) {
  const InputError e =
      ErrorOf([&] { ImportRecord(Nata(ImportFormat::kOpenFoam, "coefficient.dat")); });
  EXPECT_EQ(e.where(), "--motion");
  EXPECT_NE(e.complaint().find("coefficient.dat: a forceCoeffs file holds no motion"),
            std::string::npos)
      << e.what();
  ExpectOneLine(e);
  // A motion that ends before the record does.
  std::string motion = ReadFile(kData / "motion.csv");
  motion = motion.substr(0, motion.find("0.008,"));
  const InputError short_motion = ErrorOf([&] {
    ImportRecordFromText(Nata(ImportFormat::kOpenFoam, "coefficient.dat", "motion.csv"),
                         ReadFile(kData / "coefficient.dat"), motion);
  });
  EXPECT_EQ(short_motion.where(), "--motion");
  EXPECT_NE(
      short_motion.complaint().find("ends at t = 0.007 s, before the record's last time 0.01 s"),
      std::string::npos)
      << short_motion.what();
}

TEST(ImportErrors, AnUnknownColumnsKeyIsNamed) {
  const InputError e = ErrorOf([] { ParseColumnMapping("t_s=t,alpha_grad=AoA"); });
  EXPECT_EQ(e.where(), "--columns");
  EXPECT_NE(e.complaint().find(
                "unknown quantity \"alpha_grad\" in \"alpha_grad=AoA\" (known: t_s, t_ms,"),
            std::string::npos)
      << e.what();
  ExpectOneLine(e);
  EXPECT_EQ(ErrorOf([] { ParseColumnMapping("alpha_rad=a,alpha_deg=b"); }).complaint(),
            "\"alpha_rad\" and \"alpha_deg\" both give the pitch: give one");
  EXPECT_EQ(ErrorOf([] { ParseColumnMapping("cl"); }).complaint(),
            "\"cl\" is not KEY=COLUMN (e.g. alpha_deg=AoA)");
  ImportOptions o = Nata(ImportFormat::kCsv, "tunnel.csv");
  o.columns = {{"alpha_grad", "AoA"}};
  EXPECT_EQ(ErrorOf([&] { o.Validate(); }).where(), "--columns");
}

TEST(ImportErrors, OptionsNameTheirFlag) {
  ImportOptions o = Nata(ImportFormat::kSu2, "history.csv");
  o.depth = 0.1;
  EXPECT_EQ(ErrorOf([&] { o.Validate(); }).where(), "--depth");
  o = Nata(ImportFormat::kSu2, "history.csv");
  o.flow.velocity = 0.0;
  EXPECT_EQ(ErrorOf([&] { o.Validate(); }).where(), "--velocity");
  o = Nata(ImportFormat::kSu2, "history.csv");
  o.moment_reference = 3.0;
  EXPECT_EQ(ErrorOf([&] { o.Validate(); }).where(), "--moment-reference");
  EXPECT_EQ(ErrorOf([] { ParseImportFormat("fluent"); }).complaint(),
            "\"fluent\" is not a format (openfoam | su2 | csv)");
}

}  // namespace
}  // namespace lcokit::rom
