// The identified ROM as an AeroModel (aero/rom_model.h), checked against a ROM that is exactly
// Jones-Wagner Theodorsen (jones_wagner_rom.h): its frequency response is Theodorsen-Jones's to
// round-off, its loads and state rates are those of JonesWagnerTheodorsen at the same flow state;
// its exact Jacobian against central differences (linear and with phi^3, phi^5 terms); the file
// round trip (WriteRom / ReadRom) keeps every parameter; edited-into-nonsense files are
// InputErrors naming the key.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "jones_wagner_rom.h"
#include "lcokit/aero/rom_model.h"
#include "lcokit/aero/theodorsen.h"
#include "lcokit/core/error.h"

namespace lcokit::aero {
namespace {

namespace fs = std::filesystem;
using testing::JonesWagnerRom;
using testing::NonlinearRom;

constexpr double kA = -0.4;  // The NATA elastic axis.

SectionFlow NataSection() {
  SectionFlow s;
  s.semichord = 0.1064;
  s.elastic_axis = kA;
  s.span = 0.6;
  s.density = 1.225;
  s.lift_slope = 2.0 * M_PI;
  return s;
}

// A private temporary folder.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "lcokit_rom_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------------------------------------
// The Jones-Wagner ROM is Theodorsen-Jones.

TEST(JonesWagnerRom, FrequencyResponseIsTheodorsenJonesToRoundOff) {
  const RomParameters p = JonesWagnerRom(kA).parameters;
  for (double a : {kA, 0.0, 0.3}) {
    const RomParameters pa = JonesWagnerRom(a).parameters;
    for (double k : {1e-3, 0.01, 0.05, 0.1, 0.2, 0.5, 1.0, 3.0}) {
      const FrequencyPoint rom = FrequencyResponse(pa, a, k);
      const FrequencyPoint ref = TheodorsenFrequencyResponse(a, k, /*jones=*/true);
      // Entries are O(1) to O(pi k^2): 1e-12 relative to their size.
      auto expect = [&](std::complex<double> x, std::complex<double> y, const char* what) {
        EXPECT_LE(std::abs(x - y), 1e-12 * std::max(1.0, std::abs(y)))
            << what << " at a = " << a << ", k = " << k << ": " << x << " vs " << y;
      };
      expect(rom.cl_pitch, ref.cl_pitch, "CL per pitch");
      expect(rom.cm_pitch, ref.cm_pitch, "CM per pitch");
      expect(rom.cl_plunge, ref.cl_plunge, "CL per plunge");
      expect(rom.cm_plunge, ref.cm_plunge, "CM per plunge");
    }
  }
  // At rest the lift slope is thin-airfoil theory's.
  EXPECT_NEAR(StaticLiftSlope(p), 2.0 * M_PI, 1e-14);
}

TEST(JonesWagnerRom, LoadsAndRatesAreThoseOfJonesWagnerTheodorsen) {
  // The same flow in both models' states: Theodorsen's x_i (m) and the ROM's lags (xi_i1 rad,
  // xi_i2 m/s) are related by eps_i x_i / b = xi_i1 + xi_i2 / U + (1/2 - a) lambda_i (alpha -
  // xi_i1), the lag of the downwash angle (the last term the lag of b alpha'/U over U).
  const SectionFlow s = NataSection();
  const double b = s.semichord;
  const RomAeroModel rom(JonesWagnerRom(kA), s, "rom:jw");
  const JonesWagnerTheodorsen jw(s);
  ASSERT_EQ(rom.num_states(), 4);
  EXPECT_LE((rom.AddedMass() - jw.AddedMass()).norm(), 1e-15 * jw.AddedMass().norm());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(-1.0, 1.0);
  const double eps[2] = {kJonesEps1, kJonesEps2};
  for (int trial = 0; trial < 20; ++trial) {
    const Motion m{0.02 * r(rng), 0.2 * r(rng), 0.3 * r(rng), 2.0 * r(rng)};
    const double u = 18.0 + 4.0 * r(rng);
    double xr[4], xt[2], lag[2];
    for (int i = 0; i < 2; ++i) {
      xr[2 * i] = 0.2 * r(rng);
      xr[2 * i + 1] = 0.3 * r(rng);
      lag[i] = xr[2 * i] + xr[2 * i + 1] / u + (0.5 - kA) * eps[i] * (m.alpha - xr[2 * i]);
      xt[i] = b * lag[i] / eps[i];
    }
    Loads lr, lt;
    double dr[4], dt[2];
    rom.Evaluate(m, u, xr, &lr, dr);
    jw.Evaluate(m, u, xt, &lt, dt);
    EXPECT_NEAR(lr.lift, lt.lift, 1e-12 * std::abs(lt.lift) + 1e-13) << "trial " << trial;
    EXPECT_NEAR(lr.moment, lt.moment, 1e-12 * std::abs(lt.moment) + 1e-13) << "trial " << trial;
    for (int i = 0; i < 2; ++i) {
      const double lag_rate = dr[2 * i] + dr[2 * i + 1] / u + (0.5 - kA) * eps[i] * (m.alphadot - dr[2 * i]);
      EXPECT_NEAR(lag_rate, eps[i] * dt[i] / b, 1e-12 * std::abs(eps[i] * dt[i] / b) + 1e-13);
    }
  }
  // Held still, the settled states give Theodorsen's steady loads.
  const Motion held{0.0, 0.1, 0.0, 0.0};
  double xr[4], xt[2], dr[4], dt[2];
  rom.SteadyStates(held, 18.0, xr);
  jw.SteadyStates(held, 18.0, xt);
  Loads lr, lt;
  rom.Evaluate(held, 18.0, xr, &lr, dr);
  jw.Evaluate(held, 18.0, xt, &lt, dt);
  EXPECT_NEAR(lr.lift, lt.lift, 1e-12 * std::abs(lt.lift));
  EXPECT_NEAR(lr.moment, lt.moment, 1e-12 * std::abs(lt.moment));
  for (double d : dr) EXPECT_NEAR(d, 0.0, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// The exact Jacobian.

void ExpectJacobianMatchesCentralDifferences(const RomAeroModel& model, unsigned seed) {
  const int n = model.num_states();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> r(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    // z = (h, alpha, h', alpha', U, x): the lag angles near the motion's (phi ~ 0.3: the phi^5
    // terms matter).
    Eigen::VectorXd z(5 + n);
    z << 0.02 * r(rng), 0.3 + 0.05 * r(rng), 0.3 * r(rng), 2.0 * r(rng), 18.0 + 4.0 * r(rng),
        Eigen::VectorXd::Zero(n);
    for (int k = 0; k < n; ++k) z[5 + k] = (k % 2 == 0 || k == n - 1 ? 0.3 : 1.0) + 0.1 * r(rng);
    auto eval = [&](const Eigen::VectorXd& v) {
      const Motion m{v[0], v[1], v[2], v[3]};
      Loads l;
      Eigen::VectorXd out(2 + n);
      model.Evaluate(m, v[4], v.data() + 5, &l, out.data() + 2);
      out[0] = l.lift;
      out[1] = l.moment;
      return out;
    };
    Eigen::MatrixXd exact;
    ASSERT_TRUE(model.EvaluateJacobian(Motion{z[0], z[1], z[2], z[3]}, z[4], z.data() + 5, &exact));
    ASSERT_EQ(exact.rows(), 2 + n);
    ASSERT_EQ(exact.cols(), 5 + n);
    for (int j = 0; j < 5 + n; ++j) {
      const double step = 1e-6 * (1.0 + std::abs(z[j]));
      Eigen::VectorXd zp = z, zm = z;
      zp[j] += step;
      zm[j] -= step;
      const Eigen::VectorXd fd = (eval(zp) - eval(zm)) / (2.0 * step);
      for (int i = 0; i < 2 + n; ++i) {
        // Central differences: truncation O(step^2 f''') and round-off O(1e-16 |f| / step), both
        // below 1e-7 of the entries' scale (loads ~ 30 N, derivatives up to ~ 200).
        EXPECT_NEAR(exact(i, j), fd[i], 1e-7 * (1.0 + std::abs(fd[i])))
            << "d out " << i << " / d z " << j << ", trial " << trial;
      }
    }
  }
}

TEST(RomAeroModel, ExactJacobianOfTheLinearRomMatchesCentralDifferences) {
  ExpectJacobianMatchesCentralDifferences(
      RomAeroModel(JonesWagnerRom(kA), NataSection(), "rom:lin"), 11);
}

TEST(RomAeroModel, ExactJacobianOfTheNonlinearRomMatchesCentralDifferences) {
  const RomAeroModel model(NonlinearRom(kA), NataSection(), "rom:nl");
  ASSERT_EQ(model.num_states(), 6);  // 2 per pole, phi_cl, phi_cm.
  // The nonlinear terms are there: the loads differ from the linear ROM's at phi = 0.3.
  const RomAeroModel linear(JonesWagnerRom(kA), NataSection(), "rom:lin");
  double x[6] = {0.3, 0.0, 0.3, 0.0, 0.3, 0.3}, xdot[6];
  Loads nl, lin;
  model.Evaluate(Motion{0.0, 0.3, 0.0, 0.0}, 18.0, x, &nl, xdot);
  linear.Evaluate(Motion{0.0, 0.3, 0.0, 0.0}, 18.0, x, &lin, xdot);
  const double q_c_span = 1.225 * 18.0 * 18.0 * 0.1064 * 0.6;  // rho U^2 b span.
  EXPECT_NEAR((nl.lift - lin.lift) / q_c_span, -4.0 * std::pow(0.3, 3), 1e-12);
  EXPECT_NEAR((nl.moment - lin.moment) / (2.0 * q_c_span * 0.1064),
              0.8 * std::pow(0.3, 3) - 6.0 * std::pow(0.3, 5), 1e-12);
  ExpectJacobianMatchesCentralDifferences(model, 12);
}

TEST(RomAeroModel, RefusesAnotherElasticAxisNamingWhere) {
  try {
    const RomAeroModel model(JonesWagnerRom(-0.3), NataSection(), "rom:x", "--aero");
    FAIL() << "accepted a ROM about a = -0.3 for a section about a = -0.4";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--aero");
    EXPECT_NE(e.complaint().find("a = -0.3"), std::string::npos) << e.what();
    EXPECT_NE(e.complaint().find("a = -0.4"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The file.

void ExpectSameRom(const RomFile& a, const RomFile& b) {
  const RomParameters &p = a.parameters, &q = b.parameters;
  EXPECT_EQ(p.structure, q.structure);
  EXPECT_EQ(p.lambda, q.lambda);
  EXPECT_EQ(p.d, q.d);
  ASSERT_EQ(p.c.size(), q.c.size());
  for (std::size_t i = 0; i < p.c.size(); ++i) EXPECT_EQ(p.c[i], q.c[i]) << "C_" << i + 1;
  EXPECT_EQ(p.lambda_phi, q.lambda_phi);
  EXPECT_EQ(p.lambda_phi_cm, q.lambda_phi_cm);
  EXPECT_EQ(p.cl_poly, q.cl_poly);
  EXPECT_EQ(p.cm_poly, q.cm_poly);
  EXPECT_EQ(p.cl_used, q.cl_used);
  EXPECT_EQ(p.cm_used, q.cm_used);
  EXPECT_EQ(p.Pack(), q.Pack());
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.section.semichord, b.section.semichord);
  EXPECT_EQ(a.section.elastic_axis, b.section.elastic_axis);
  EXPECT_EQ(a.section.flow_model, b.section.flow_model);
  const RomEnvelope &e = a.envelope, &f = b.envelope;
  EXPECT_EQ(e.max_alpha, f.max_alpha);
  EXPECT_EQ(e.max_plunge, f.max_plunge);
  EXPECT_EQ(e.k_min, f.k_min);
  EXPECT_EQ(e.k_max, f.k_max);
  EXPECT_EQ(e.velocity_min, f.velocity_min);
  EXPECT_EQ(e.velocity_max, f.velocity_max);
  EXPECT_EQ(e.reynolds_min, f.reynolds_min);
  EXPECT_EQ(e.reynolds_max, f.reynolds_max);
  EXPECT_EQ(a.datasets, b.datasets);
  EXPECT_EQ(a.metrics, b.metrics);
  EXPECT_EQ(a.format, b.format);
}

// Numbers that are not short decimals, so that the round trip is seen to be exact.
RomFile OddRom(bool nonlinear) {
  RomFile rom = nonlinear ? NonlinearRom(kA) : JonesWagnerRom(kA);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> r(-1.0, 1.0);
  RomParameters& p = rom.parameters;
  p.lambda = {0.0455 + 1e-3 / 3.0, 0.3 * M_PI / 3.0, 1.0 / 7.0};
  p.c.push_back(Eigen::Matrix<double, 2, 3>::Zero());
  for (auto& c : p.c)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < kRomLagInputs; ++j) c(i, j) += r(rng) / 3.0;
  p.d(1, 2) += std::sqrt(2.0) * 1e-9;
  if (nonlinear) {
    p.lambda_phi = std::exp(-1.0 / 3.0);
    p.lambda_phi_cm = std::exp(-1.0 / 7.0);
    p.cm_poly[1] = -6.0 - 1.0 / 3.0;
  }
  const int n = static_cast<int>(p.Pack().size());
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = r(rng);
  rom.covariance = g * g.transpose() * 1e-3;
  rom.section.semichord = 0.1064 + 1e-12;
  rom.section.flow_model = "sa";
  rom.envelope.max_alpha = 0.25 + 1.0 / 3.0e4;
  rom.envelope.max_plunge = 0.3 / 7.0;
  rom.envelope.k_min = 0.02 / 3.0;
  rom.envelope.k_max = 0.4 / 3.0;
  rom.envelope.velocity_min = 14.0 / 3.0;
  rom.envelope.velocity_max = 22.0 + 1.0 / 3.0;
  rom.envelope.reynolds_min = 1.99e5 / 3.0;
  rom.envelope.reynolds_max = 3.1e5 + 1.0 / 3.0;
  rom.datasets = nlohmann::json::array(
      {{{"name", "pitch-14"}, {"hash", "0123456789abcdef"}, {"velocity", 14.0}, {"role", "fit"}}});
  rom.metrics = {{"cost", 1.0 / 3.0}, {"converged", true}};
  rom.lcokit_version = "test";
  return rom;
}

TEST(RomFile, RoundTripKeepsEveryParameterExactly) {
  const TempDir dir;
  for (bool nonlinear : {false, true}) {
    const RomFile rom = OddRom(nonlinear);
    const fs::path file = dir.path() / (nonlinear ? "nl.rom.json" : "lin.rom.json");
    WriteRom(file, rom);
    const RomFile back = ReadRom(file);
    SCOPED_TRACE(nonlinear ? "nonlinear" : "linear");
    ExpectSameRom(rom, back);
    EXPECT_EQ(back.lcokit_version, "test");
    // And the second generation is the same file, byte for byte.
    const fs::path again = dir.path() / "again.rom.json";
    WriteRom(again, back);
    std::ifstream a(file), b(again);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_EQ(sa.str(), sb.str());
  }
}

// Format 1 (a lag state per input, the pitch rate's too) is read as the same model in format 2's
// form: the same frequency response, and the covariance carried through the map's Jacobian.
TEST(RomFile, FormatOneIsReadAsTheSameModelWithItsCovarianceMapped) {
  const TempDir dir;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> r(-1.0, 1.0);
  RomFile old = OddRom(true);
  RomParameters& p = old.parameters;
  for (auto& c : p.c) c.col(2) << r(rng), r(rng);  // Pitch-rate lags, as format 1 fitted them.
  p.lambda_phi_cm = p.lambda_phi;                  // Format 1: one separation lag.
  // Format 1's packing: log lambda, C (six per pole), D, log lambda_phi, the used terms.
  std::vector<double> packed;
  for (double l : p.lambda) packed.push_back(std::log(l));
  for (const auto& c : p.c)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) packed.push_back(c(i, j));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) packed.push_back(p.d(i, j));
  packed.push_back(std::log(p.lambda_phi));
  for (std::size_t q = 0; q < kRomPowers.size(); ++q)
    if (p.cl_used[q]) packed.push_back(p.cl_poly[q]);
  for (std::size_t q = 0; q < kRomPowers.size(); ++q)
    if (p.cm_used[q]) packed.push_back(p.cm_poly[q]);
  const int n_old = static_cast<int>(packed.size());
  Eigen::MatrixXd g(n_old, n_old);
  for (int i = 0; i < n_old; ++i)
    for (int j = 0; j < n_old; ++j) g(i, j) = r(rng);
  const Eigen::MatrixXd cov_old = g * g.transpose() * 1e-3;
  // The file as format 1 wrote it.
  const fs::path file = dir.path() / "old.rom.json";
  {
    RomFile tmp = old;
    tmp.parameters.c.assign(p.c.size(), Eigen::Matrix<double, 2, 3>::Zero());
    tmp.covariance.resize(0, 0);
    WriteRom(file, tmp);
  }
  std::ifstream in(file);
  nlohmann::json j = nlohmann::json::parse(in);
  in.close();
  j["format"] = 1;
  j["nonlinear"].erase("lambda_phi_cm");
  j["linear"]["c"] = nlohmann::json::array();
  for (const auto& c : p.c)
    j["linear"]["c"].push_back({{c(0, 0), c(0, 1), c(0, 2)}, {c(1, 0), c(1, 1), c(1, 2)}});
  j["parameters"]["values"] = packed;
  j["parameters"]["covariance"] = nlohmann::json::array();
  for (int i = 0; i < n_old; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < n_old; ++k) row.push_back(cov_old(i, k));
    j["parameters"]["covariance"].push_back(row);
  }
  std::ofstream(file) << j.dump(1);
  const RomFile back = ReadRom(file);
  EXPECT_EQ(back.format, 2);
  EXPECT_EQ(back.parameters.num_states(), 2 * 3 + 2);
  EXPECT_EQ(back.parameters.lambda_phi_cm, p.lambda_phi);
  for (const auto& c : back.parameters.c) EXPECT_TRUE(c.col(2).isZero(0.0));
  for (double k : {0.01, 0.1, 0.45, 2.0}) {
    const FrequencyPoint a = FrequencyResponse(p, kA, k), b = FrequencyResponse(back.parameters, kA, k);
    for (auto [x, y] : {std::pair{a.cl_pitch, b.cl_pitch}, std::pair{a.cm_pitch, b.cm_pitch},
                        std::pair{a.cl_plunge, b.cl_plunge}, std::pair{a.cm_plunge, b.cm_plunge}})
      EXPECT_LE(std::abs(x - y), 1e-12 * std::max(1.0, std::abs(x))) << "k " << k;
  }
  // The Jacobian of the map against central differences of it, and the covariance through it.
  Eigen::MatrixXd jac;
  ConvertFormat1(p, &jac);
  ASSERT_EQ(jac.cols(), n_old);
  ASSERT_EQ(jac.rows(), static_cast<int>(back.parameters.Pack().size()));
  auto map = [&](const std::vector<double>& v) {
    RomParameters q = p;
    std::size_t k = 0;
    for (double& l : q.lambda) l = std::exp(v[k++]);
    for (auto& c : q.c)
      for (int i = 0; i < 2; ++i)
        for (int jj = 0; jj < 3; ++jj) c(i, jj) = v[k++];
    for (int i = 0; i < 2; ++i)
      for (int jj = 0; jj < 3; ++jj) q.d(i, jj) = v[k++];
    q.lambda_phi = q.lambda_phi_cm = std::exp(v[k++]);
    for (std::size_t m = 0; m < kRomPowers.size(); ++m)
      if (q.cl_used[m]) q.cl_poly[m] = v[k++];
    for (std::size_t m = 0; m < kRomPowers.size(); ++m)
      if (q.cm_used[m]) q.cm_poly[m] = v[k++];
    const std::vector<double> out = ConvertFormat1(q).Pack();
    return Eigen::Map<const Eigen::VectorXd>(out.data(), static_cast<int>(out.size())).eval();
  };
  for (int c = 0; c < n_old; ++c) {
    std::vector<double> vp = packed, vm = packed;
    const double h = 1e-6 * (1.0 + std::abs(packed[c]));
    vp[c] += h;
    vm[c] -= h;
    const Eigen::VectorXd fd = (map(vp) - map(vm)) / (2.0 * h);
    for (int i = 0; i < jac.rows(); ++i) EXPECT_NEAR(jac(i, c), fd[i], 1e-7 * (1.0 + std::abs(fd[i]))) << i << ", " << c;
  }
  EXPECT_LE((back.covariance - jac * cov_old * jac.transpose()).norm(), 1e-14 * cov_old.norm());
}

// A ROM file edited into nonsense: ReadRom names the key (where() = "FILE: KEY") and the value.
struct BadRomCase {
  std::string name;
  bool nonlinear;
  std::function<void(nlohmann::json&)> edit;
  std::string key;                 // Expected after "FILE: ".
  std::vector<std::string> parts;  // In the complaint.
};

class BadRomFile : public ::testing::TestWithParam<BadRomCase> {};

TEST_P(BadRomFile, IsAnInputErrorNamingTheKey) {
  const BadRomCase& bad = GetParam();
  const TempDir dir;
  const fs::path good = dir.path() / "good.rom.json", file = dir.path() / "bad.rom.json";
  WriteRom(good, OddRom(bad.nonlinear));
  std::ifstream in(good);
  nlohmann::json j = nlohmann::json::parse(in);
  bad.edit(j);
  std::ofstream(file) << j.dump(1);
  try {
    ReadRom(file);
    FAIL() << "accepted: " << bad.name;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), file.string() + (bad.key.empty() ? "" : ": " + bad.key)) << e.what();
    for (const auto& part : bad.parts)
      EXPECT_NE(e.complaint().find(part), std::string::npos)
          << "'" << part << "' not in: " << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Edits, BadRomFile,
    ::testing::Values(
        BadRomCase{"NegativePole",
                   false,
                   [](nlohmann::json& j) { j["linear"]["poles"][1] = -0.3; },
                   "linear.poles[1]",
                   {"-0.3", "not positive"}},
        BadRomCase{"ZeroPole",
                   false,
                   [](nlohmann::json& j) { j["linear"]["poles"][0] = 0.0; },
                   "linear.poles[0]",
                   {"not positive"}},
        BadRomCase{"NoPoles",
                   false,
                   [](nlohmann::json& j) { j["linear"]["poles"] = nlohmann::json::array(); },
                   "linear.poles",
                   {"non-empty"}},
        BadRomCase{"DWithTwoColumns",
                   false,
                   [](nlohmann::json& j) {
                     j["linear"]["d"] = {{1.0, 2.0}, {3.0, 4.0}};
                   },
                   "linear.d",
                   {"row 1", "3 numbers"}},
        BadRomCase{"DWithOneRow",
                   false,
                   [](nlohmann::json& j) {
                     j["linear"]["d"] = {{1.0, 2.0, 3.0}};
                   },
                   "linear.d",
                   {"2 x 3"}},
        BadRomCase{"OneCMatrixTooFew",
                   false,
                   [](nlohmann::json& j) { j["linear"]["c"].erase(2); },
                   "linear.c",
                   {"one 2 x 2 matrix per pole", "3"}},
        BadRomCase{"NanAsAString",
                   false,
                   [](nlohmann::json& j) { j["linear"]["c"][0][1][1] = "NaN"; },
                   "linear.c[0][1][1]",
                   {"\"NaN\"", "not a number"}},
        BadRomCase{"NullNumber",
                   false,
                   [](nlohmann::json& j) { j["linear"]["d"][0][0] = nullptr; },
                   "linear.d[0][0]",
                   {"null", "not a number"}},
        BadRomCase{"MissingEnvelopeKey",
                   false,
                   [](nlohmann::json& j) { j["envelope"].erase("k_max"); },
                   "envelope.k_max",
                   {"missing"}},
        BadRomCase{"MissingSection",
                   false,
                   [](nlohmann::json& j) { j.erase("section"); },
                   "section",
                   {"missing"}},
        BadRomCase{"NegativeSemichord",
                   false,
                   [](nlohmann::json& j) { j["section"]["semichord_m"] = -0.1; },
                   "section.semichord_m",
                   {"positive"}},
        BadRomCase{"WrongKind",
                   false,
                   [](nlohmann::json& j) { j["kind"] = "lcokit-dataset"; },
                   "kind",
                   {"lcokit-rom"}},
        BadRomCase{
            "UnknownFormat", false, [](nlohmann::json& j) { j["format"] = 7; }, "format", {"7"}},
        BadRomCase{"UnknownStructure",
                   false,
                   [](nlohmann::json& j) { j["structure"] = "quadratic"; },
                   "structure",
                   {"\"quadratic\"", "linear, nonlinear"}},
        BadRomCase{"CovarianceOfTheWrongSize",
                   false,
                   [](nlohmann::json& j) { j["parameters"]["covariance"] = {{1.0}}; },
                   "parameters.covariance",
                   {"21 x 21"}},
        BadRomCase{"EnvelopeBandReversed",
                   false,
                   [](nlohmann::json& j) { j["envelope"]["k_max"] = 0.0; },
                   "envelope.k_max",
                   {"below k_min"}},
        BadRomCase{"MissingLambdaPhi",
                   true,
                   [](nlohmann::json& j) { j["nonlinear"].erase("lambda_phi"); },
                   "nonlinear.lambda_phi",
                   {"missing"}},
        BadRomCase{"MissingLambdaPhiOfTheMoment",
                   true,
                   [](nlohmann::json& j) { j["nonlinear"].erase("lambda_phi_cm"); },
                   "nonlinear.lambda_phi_cm",
                   {"missing"}},
        BadRomCase{"NegativeLambdaPhi",
                   true,
                   [](nlohmann::json& j) { j["nonlinear"]["lambda_phi"] = -1.0; },
                   "nonlinear.lambda_phi",
                   {"not positive"}},
        BadRomCase{"TermOutsideTheLibrary",
                   true,
                   [](nlohmann::json& j) { j["nonlinear"]["cl"]["phi^4"] = 1.0; },
                   "nonlinear.cl.phi^4",
                   {"phi^3, phi^5"}},
        BadRomCase{
            "NotJson", false, [](nlohmann::json& j) { j = "not a rom"; }, "kind", {"lcokit-rom"}}),
    [](const auto& info) { return info.param.name; });

TEST(RomFile, TextThatIsNotJsonIsNamed) {
  const TempDir dir;
  const fs::path file = dir.path() / "x.rom.json";
  std::ofstream(file) << "{ \"kind\": \"lcokit-rom\", ";
  try {
    ReadRom(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), file.string());
    EXPECT_NE(e.complaint().find("not JSON"), std::string::npos) << e.what();
  }
}

TEST(LoadRomAeroModel, NamesWhereForNoFileAMissingFileAndAnotherAxis) {
  const TempDir dir;
  auto where_of = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const InputError& e) {
      return e.where() + " | " + e.complaint();
    }
    return "accepted";
  };
  EXPECT_NE(
      where_of([&] { LoadRomAeroModel("", NataSection(), "--aero"); }).find("--aero | rom: needs"),
      std::string::npos);
  const std::string missing =
      where_of([&] { LoadRomAeroModel(dir.path() / "none.rom.json", NataSection(), "--aero"); });
  EXPECT_NE(missing.find("--aero | no ROM file"), std::string::npos) << missing;
  const fs::path other = dir.path() / "other.rom.json";
  WriteRom(other, JonesWagnerRom(-0.3));
  const std::string axis = where_of([&] { LoadRomAeroModel(other, NataSection(), "--aero"); });
  EXPECT_NE(axis.find("--aero | the ROM's moment is about a = -0.3"), std::string::npos) << axis;
  const fs::path good = dir.path() / "jw.rom.json";
  WriteRom(good, JonesWagnerRom(kA));
  const auto model = LoadRomAeroModel(good, NataSection(), "--aero");
  EXPECT_EQ(model->name(), "rom:" + good.string());
  EXPECT_EQ(model->num_states(), 4);
}

}  // namespace
}  // namespace lcokit::aero
