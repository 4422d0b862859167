#include "lcokit/aero/rom_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lcokit/aero/theodorsen.h"
#include "lcokit/core/atomic_file.h"
#include "lcokit/core/error.h"
#include "lcokit/core/version.h"

namespace lcokit::aero {

RomStructure ParseRomStructure(const std::string& name, const std::string& where) {
  if (name == "linear") return RomStructure::kLinear;
  if (name == "nonlinear") return RomStructure::kNonlinear;
  throw InputError(where, "\"" + name + "\" is not a ROM structure (linear, nonlinear)");
}

std::string ToString(RomStructure structure) {
  return structure == RomStructure::kLinear ? "linear" : "nonlinear";
}

bool RomParameters::has_phi_cl() const {
  return structure == RomStructure::kNonlinear && std::find(cl_used.begin(), cl_used.end(), true) != cl_used.end();
}

bool RomParameters::has_phi_cm() const {
  return structure == RomStructure::kNonlinear && std::find(cm_used.begin(), cm_used.end(), true) != cm_used.end();
}

std::vector<double> RomParameters::Pack() const {
  std::vector<double> v;
  for (double l : lambda) v.push_back(std::log(l));
  for (const auto& ci : c)
    for (int r = 0; r < 2; ++r)
      for (int j = 0; j < kRomLagInputs; ++j) v.push_back(ci(r, j));
  for (int r = 0; r < 2; ++r)
    for (int j = 0; j < 3; ++j) v.push_back(d(r, j));
  if (structure == RomStructure::kNonlinear) {
    if (has_phi_cl()) v.push_back(std::log(lambda_phi));
    if (has_phi_cm()) v.push_back(std::log(lambda_phi_cm));
    for (std::size_t p = 0; p < kRomPowers.size(); ++p)
      if (cl_used[p]) v.push_back(cl_poly[p]);
    for (std::size_t p = 0; p < kRomPowers.size(); ++p)
      if (cm_used[p]) v.push_back(cm_poly[p]);
  }
  return v;
}

void RomParameters::Unpack(const std::vector<double>& v) {
  std::size_t k = 0;
  for (double& l : lambda) l = std::exp(v.at(k++));
  for (auto& ci : c) {
    ci.setZero();
    for (int r = 0; r < 2; ++r)
      for (int j = 0; j < kRomLagInputs; ++j) ci(r, j) = v.at(k++);
  }
  for (int r = 0; r < 2; ++r)
    for (int j = 0; j < 3; ++j) d(r, j) = v.at(k++);
  if (structure == RomStructure::kNonlinear) {
    if (has_phi_cl()) lambda_phi = std::exp(v.at(k++));
    if (has_phi_cm()) lambda_phi_cm = std::exp(v.at(k++));
    for (std::size_t p = 0; p < kRomPowers.size(); ++p) cl_poly[p] = cl_used[p] ? v.at(k++) : 0.0;
    for (std::size_t p = 0; p < kRomPowers.size(); ++p) cm_poly[p] = cm_used[p] ? v.at(k++) : 0.0;
  }
  LCOKIT_CHECK(k == v.size());
}

std::vector<std::string> RomParameters::PackedNames() const {
  static const char* kIn[3] = {"alpha", "hdot/U", "b alphadot/U"};
  static const char* kOut[2] = {"cl", "cm"};
  std::vector<std::string> names;
  for (int i = 0; i < order(); ++i) names.push_back(fmt::format("log lambda_{}", i + 1));
  for (int i = 0; i < order(); ++i)
    for (int r = 0; r < 2; ++r)
      for (int j = 0; j < kRomLagInputs; ++j) names.push_back(fmt::format("c_{} {} <- {}", i + 1, kOut[r], kIn[j]));
  for (int r = 0; r < 2; ++r)
    for (int j = 0; j < 3; ++j) names.push_back(fmt::format("d {} <- {}", kOut[r], kIn[j]));
  if (structure == RomStructure::kNonlinear) {
    if (has_phi_cl()) names.push_back("log lambda_phi");
    if (has_phi_cm()) names.push_back("log lambda_phi_cm");
    for (std::size_t p = 0; p < kRomPowers.size(); ++p)
      if (cl_used[p]) names.push_back(fmt::format("cl phi^{}", kRomPowers[p]));
    for (std::size_t p = 0; p < kRomPowers.size(); ++p)
      if (cm_used[p]) names.push_back(fmt::format("cm phi^{}", kRomPowers[p]));
  }
  return names;
}

std::string RomParameters::Problem() const {
  if (lambda.empty()) return "the model has no lag poles (order 0)";
  if (c.size() != lambda.size()) return "one C matrix per pole is needed";
  for (std::size_t i = 0; i < lambda.size(); ++i)
    if (!(std::isfinite(lambda[i]) && lambda[i] > 0.0))
      return fmt::format("pole {} is {}: lag poles must be positive and finite", i + 1, lambda[i]);
  for (const auto& ci : c) {
    if (!ci.allFinite()) return "a C matrix has a non-finite entry";
    if (!ci.col(2).isZero(0.0)) return "a C matrix has a pitch-rate lag column (format 1's): ConvertFormat1";
  }
  if (!d.allFinite()) return "the D matrix has a non-finite entry";
  if (structure == RomStructure::kNonlinear) {
    if (has_phi_cl() && !(std::isfinite(lambda_phi) && lambda_phi > 0.0))
      return fmt::format("lambda_phi is {}: it must be positive and finite", lambda_phi);
    if (has_phi_cm() && !(std::isfinite(lambda_phi_cm) && lambda_phi_cm > 0.0))
      return fmt::format("lambda_phi_cm is {}: it must be positive and finite", lambda_phi_cm);
    if (cl_poly.size() != kRomPowers.size() || cm_poly.size() != kRomPowers.size() ||
        cl_used.size() != kRomPowers.size() || cm_used.size() != kRomPowers.size())
      return "the nonlinear terms do not match the library {phi^3, phi^5}";
    for (std::size_t p = 0; p < kRomPowers.size(); ++p)
      if (!std::isfinite(cl_poly[p]) || !std::isfinite(cm_poly[p])) return "a nonlinear coefficient is not finite";
  }
  return {};
}

std::string RomEnvelope::Outside(double alpha_amplitude, double plunge_over_b, double k,
                                 double velocity) const {
  const double tol = 1.0 + 1e-9;
  std::vector<std::string> out;
  if (alpha_amplitude > max_alpha * tol)
    out.push_back(fmt::format("pitch amplitude {:.4g} rad above the trained {:.4g} rad", alpha_amplitude, max_alpha));
  if (plunge_over_b > max_plunge * tol)
    out.push_back(fmt::format("plunge amplitude {:.4g} b above the trained {:.4g} b", plunge_over_b, max_plunge));
  if (k > 0.0 && (k < k_min / tol || k > k_max * tol))
    out.push_back(fmt::format("reduced frequency {:.4g} outside the trained {:.4g}-{:.4g}", k, k_min, k_max));
  if (velocity > 0.0 && (velocity < velocity_min / tol || velocity > velocity_max * tol))
    out.push_back(fmt::format("velocity {:.4g} m/s outside the trained {:.4g}-{:.4g} m/s", velocity,
                              velocity_min, velocity_max));
  std::string s;
  for (const auto& o : out) s += (s.empty() ? "" : "; ") + o;
  return s;
}

namespace {

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(r, j));
    rows.push_back(row);
  }
  return rows;
}

// Reading with one-line errors naming the file and the key.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(file_ + ": " + key, what);
  }
  const nlohmann::json& Get(const nlohmann::json& j, const std::string& name, const std::string& key) const {
    if (!j.is_object() || !j.contains(name)) Fail(key, "missing");
    return j.at(name);
  }
  double Number(const nlohmann::json& j, const std::string& key) const {
    if (!j.is_number()) Fail(key, fmt::format("{} is not a number", j.dump()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(key, "not finite");
    return v;
  }
  double Number(const nlohmann::json& parent, const std::string& name, const std::string& key) const {
    return Number(Get(parent, name, key), key);
  }
  Eigen::MatrixXd Matrix(const nlohmann::json& j, int rows, int cols, const std::string& key) const {
    if (!j.is_array() || static_cast<int>(j.size()) != rows)
      Fail(key, fmt::format("must be a {} x {} array of numbers", rows, cols));
    Eigen::MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r) {
      if (!j[r].is_array() || static_cast<int>(j[r].size()) != cols)
        Fail(key, fmt::format("row {} must hold {} numbers", r + 1, cols));
      for (int c = 0; c < cols; ++c) m(r, c) = Number(j[r][c], fmt::format("{}[{}][{}]", key, r, c));
    }
    return m;
  }

 private:
  std::string file_;
};

}  // namespace

nlohmann::json EnvelopeJson(const RomEnvelope& e) {
  return {{"max_alpha_rad", e.max_alpha},       {"max_plunge_over_b", e.max_plunge},
          {"k_min", e.k_min},                   {"k_max", e.k_max},
          {"velocity_min_m_s", e.velocity_min}, {"velocity_max_m_s", e.velocity_max},
          {"reynolds_min", e.reynolds_min},     {"reynolds_max", e.reynolds_max}};
}

std::vector<double> StandardErrors(const RomFile& rom) {
  std::vector<double> se;
  for (int i = 0; i < rom.covariance.rows(); ++i) se.push_back(std::sqrt(std::max(0.0, rom.covariance(i, i))));
  return se;
}

void WriteRom(const std::filesystem::path& path, const RomFile& rom) {
  const RomParameters& p = rom.parameters;
  nlohmann::json j;
  j["kind"] = "lcokit-rom";
  j["format"] = rom.format;
  j["lcokit_version"] = rom.lcokit_version.empty() ? std::string(Version()) : rom.lcokit_version;
  j["structure"] = ToString(p.structure);
  j["model"] = {
      {"time", "reduced time s = U t / b"},
      {"inputs", {"alpha (rad, about the elastic axis, nose up)", "hdot / U (h positive down)", "b alphadot / U"}},
      {"outputs", {"cl on q c", "cm about the elastic axis on q c^2"}},
      {"linear", "d xi_ij/ds = lambda_i (u_j - xi_ij), j = alpha, hdot/U; y = D u + sum_i C_i xi_i"},
      {"nonlinear", "d phi/ds = lambda_phi (w - phi), w = alpha + hdot/U + (1/2 - a) b alphadot/U; "
                    "y += sum_p P_p phi^p; phi_cl with lambda_phi, phi_cm with lambda_phi_cm"},
      {"added_mass", "potential flow (Theodorsen's non-circulatory acceleration terms), not in C, D"}};
  j["section"] = {{"semichord_m", rom.section.semichord},
                  {"elastic_axis", rom.section.elastic_axis},
                  {"flow_model", rom.section.flow_model}};
  nlohmann::json lin;
  lin["poles"] = p.lambda;
  lin["d"] = MatrixJson(p.d);
  lin["c"] = nlohmann::json::array();
  for (const auto& ci : p.c) lin["c"].push_back(MatrixJson(ci.leftCols(kRomLagInputs)));
  j["linear"] = lin;
  if (p.structure == RomStructure::kNonlinear) {
    nlohmann::json nl;
    if (p.has_phi_cl()) nl["lambda_phi"] = p.lambda_phi;
    if (p.has_phi_cm()) nl["lambda_phi_cm"] = p.lambda_phi_cm;
    nl["cl"] = nlohmann::json::object();
    nl["cm"] = nlohmann::json::object();
    for (std::size_t q = 0; q < kRomPowers.size(); ++q) {
      if (p.cl_used[q]) nl["cl"][fmt::format("phi^{}", kRomPowers[q])] = p.cl_poly[q];
      if (p.cm_used[q]) nl["cm"][fmt::format("phi^{}", kRomPowers[q])] = p.cm_poly[q];
    }
    j["nonlinear"] = nl;
  }
  nlohmann::json par;
  par["names"] = p.PackedNames();
  par["values"] = p.Pack();
  if (rom.covariance.size() > 0) {
    par["standard_errors"] = StandardErrors(rom);
    par["covariance"] = MatrixJson(rom.covariance);
  } else {
    par["standard_errors"] = nullptr;
    par["covariance"] = nullptr;
  }
  j["parameters"] = par;
  j["envelope"] = EnvelopeJson(rom.envelope);
  j["datasets"] = rom.datasets.is_null() ? nlohmann::json::array() : rom.datasets;
  j["metrics"] = rom.metrics.is_null() ? nlohmann::json::object() : rom.metrics;
  WriteFileAtomically(path, j.dump(1) + "\n");
}

RomFile ReadRom(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(file, "cannot read the ROM file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, std::string("not JSON: ") + e.what());
  }
  const Reader r(file);
  auto string_of = [&](const nlohmann::json& parent, const char* name, const std::string& key, const std::string& fallback) {
    if (!parent.contains(name)) return fallback;
    if (!parent[name].is_string()) r.Fail(key, "must be a string");
    return parent[name].get<std::string>();
  };
  if (!j.is_object() || string_of(j, "kind", "kind", "") != "lcokit-rom")
    r.Fail("kind", "not a lcokit ROM file (kind \"lcokit-rom\")");
  RomFile rom;
  const double format = r.Number(j, "format", "format");
  if (format != 1.0 && format != 2.0) r.Fail("format", fmt::format("{} is not a known format (1, 2)", format));
  const bool format1 = format == 1.0;
  rom.format = 2;
  rom.lcokit_version = string_of(j, "lcokit_version", "lcokit_version", "");
  const nlohmann::json& st = r.Get(j, "structure", "structure");
  if (!st.is_string()) r.Fail("structure", "must be \"linear\" or \"nonlinear\"");
  RomParameters& p = rom.parameters;
  p.structure = ParseRomStructure(st.get<std::string>(), file + ": structure");
  const nlohmann::json& sec = r.Get(j, "section", "section");
  rom.section.semichord = r.Number(sec, "semichord_m", "section.semichord_m");
  if (!(rom.section.semichord > 0.0)) r.Fail("section.semichord_m", "must be positive");
  rom.section.elastic_axis = r.Number(sec, "elastic_axis", "section.elastic_axis");
  rom.section.flow_model = string_of(sec, "flow_model", "section.flow_model", "unknown");
  const nlohmann::json& lin = r.Get(j, "linear", "linear");
  const nlohmann::json& poles = r.Get(lin, "poles", "linear.poles");
  if (!poles.is_array() || poles.empty()) r.Fail("linear.poles", "must be a non-empty array of positive numbers");
  for (std::size_t i = 0; i < poles.size(); ++i) {
    const std::string key = fmt::format("linear.poles[{}]", i);
    const double l = r.Number(poles[i], key);
    if (!(l > 0.0)) r.Fail(key, fmt::format("{} is not positive: a lag pole must be, for stability", l));
    p.lambda.push_back(l);
  }
  p.d = r.Matrix(r.Get(lin, "d", "linear.d"), 2, 3, "linear.d");
  const nlohmann::json& cs = r.Get(lin, "c", "linear.c");
  const int c_cols = format1 ? 3 : kRomLagInputs;
  if (!cs.is_array() || cs.size() != poles.size())
    r.Fail("linear.c", fmt::format("must hold one 2 x {} matrix per pole ({})", c_cols, poles.size()));
  for (std::size_t i = 0; i < cs.size(); ++i) {
    Eigen::Matrix<double, 2, 3> ci = Eigen::Matrix<double, 2, 3>::Zero();
    ci.leftCols(c_cols) = r.Matrix(cs[i], 2, c_cols, fmt::format("linear.c[{}]", i));
    p.c.push_back(ci);
  }
  p.cl_poly.assign(kRomPowers.size(), 0.0);
  p.cm_poly.assign(kRomPowers.size(), 0.0);
  p.cl_used.assign(kRomPowers.size(), false);
  p.cm_used.assign(kRomPowers.size(), false);
  if (p.structure == RomStructure::kNonlinear) {
    const nlohmann::json& nl = r.Get(j, "nonlinear", "nonlinear");
    for (const char* out : {"cl", "cm"}) {
      const nlohmann::json& terms = r.Get(nl, out, std::string("nonlinear.") + out);
      if (!terms.is_object()) r.Fail(std::string("nonlinear.") + out, "must be an object of terms {\"phi^3\": ...}");
      for (const auto& [name, value] : terms.items()) {
        const std::string key = std::string("nonlinear.") + out + "." + name;
        std::size_t q = 0;
        while (q < kRomPowers.size() && name != fmt::format("phi^{}", kRomPowers[q])) ++q;
        if (q == kRomPowers.size()) r.Fail(key, "is not a term of the library (phi^3, phi^5)");
        const double v = r.Number(value, key);
        (std::string(out) == "cl" ? p.cl_poly : p.cm_poly)[q] = v;
        if (std::string(out) == "cl") p.cl_used[q] = true; else p.cm_used[q] = true;
      }
    }
    if (!p.has_phi_cl() && !p.has_phi_cm()) r.Fail("nonlinear", "has no terms: a nonlinear model has at least one");
    // Format 1 had one lag for both outputs (lambda_phi); format 2 one per output with terms.
    auto lag = [&](const char* name) {
      const double l = r.Number(nl, name, std::string("nonlinear.") + name);
      if (!(l > 0.0)) r.Fail(std::string("nonlinear.") + name, fmt::format("{} is not positive", l));
      return l;
    };
    if (format1) {
      p.lambda_phi = p.lambda_phi_cm = lag("lambda_phi");
    } else {
      if (p.has_phi_cl()) p.lambda_phi = lag("lambda_phi");
      if (p.has_phi_cm()) p.lambda_phi_cm = lag("lambda_phi_cm");
    }
  }
  const RomParameters as_read = p;
  Eigen::MatrixXd jacobian;
  if (format1) p = ConvertFormat1(as_read, &jacobian);
  const std::string problem = p.Problem();
  if (!problem.empty()) r.Fail("linear", problem);
  const nlohmann::json& par = r.Get(j, "parameters", "parameters");
  if (par.contains("covariance") && !par["covariance"].is_null()) {
    const int n = format1 ? static_cast<int>(jacobian.cols()) : static_cast<int>(p.Pack().size());
    rom.covariance = r.Matrix(par["covariance"], n, n, "parameters.covariance");
    if (format1) rom.covariance = jacobian * rom.covariance * jacobian.transpose();
  }
  const nlohmann::json& env = r.Get(j, "envelope", "envelope");
  RomEnvelope& e = rom.envelope;
  e.max_alpha = r.Number(env, "max_alpha_rad", "envelope.max_alpha_rad");
  e.max_plunge = r.Number(env, "max_plunge_over_b", "envelope.max_plunge_over_b");
  e.k_min = r.Number(env, "k_min", "envelope.k_min");
  e.k_max = r.Number(env, "k_max", "envelope.k_max");
  e.velocity_min = r.Number(env, "velocity_min_m_s", "envelope.velocity_min_m_s");
  e.velocity_max = r.Number(env, "velocity_max_m_s", "envelope.velocity_max_m_s");
  e.reynolds_min = r.Number(env, "reynolds_min", "envelope.reynolds_min");
  e.reynolds_max = r.Number(env, "reynolds_max", "envelope.reynolds_max");
  if (!(e.max_alpha > 0.0)) r.Fail("envelope.max_alpha_rad", "must be positive");
  const std::pair<double, const char*> non_negative[] = {{e.max_plunge, "envelope.max_plunge_over_b"},
                                                         {e.k_min, "envelope.k_min"},
                                                         {e.velocity_min, "envelope.velocity_min_m_s"},
                                                         {e.reynolds_min, "envelope.reynolds_min"}};
  for (const auto& [v, key] : non_negative)
    if (v < 0.0) r.Fail(key, fmt::format("{} must not be negative", v));
  if (e.reynolds_max < e.reynolds_min) r.Fail("envelope.reynolds_max", "is below reynolds_min");
  if (e.k_max < e.k_min) r.Fail("envelope.k_max", "is below k_min");
  if (e.velocity_max < e.velocity_min) r.Fail("envelope.velocity_max_m_s", "is below velocity_min_m_s");
  rom.datasets = j.value("datasets", nlohmann::json::array());
  rom.metrics = j.value("metrics", nlohmann::json::object());
  return rom;
}

RomParameters ConvertFormat1(const RomParameters& old, Eigen::MatrixXd* jacobian) {
  RomParameters p = old;
  const int n = old.order();
  for (int i = 0; i < n; ++i) {
    const double l = old.lambda[i];
    p.d.col(0) += l * old.c[i].col(2);
    p.c[i].col(0) -= l * old.c[i].col(2);
    p.c[i].col(2).setZero();
  }
  if (jacobian != nullptr) {
    // Format 1's packing: log lambda (n), C (6 n: row-major 2 x 3 per pole), D (6), then for a
    // nonlinear model one log lambda_phi (of both outputs) and the terms; format 2 has a log
    // lambda_phi per output with terms.
    const bool nl = p.structure == RomStructure::kNonlinear;
    const int lags_new = (p.has_phi_cl() ? 1 : 0) + (p.has_phi_cm() ? 1 : 0);
    const int terms = static_cast<int>(p.Pack().size()) - (n + 4 * n + 6) - lags_new;
    const int n_old = n + 6 * n + 6 + (nl ? 1 : 0) + terms, n_new = n + 4 * n + 6 + lags_new + terms;
    Eigen::MatrixXd& J = *jacobian;
    J.setZero(n_new, n_old);
    for (int i = 0; i < n; ++i) J(i, i) = 1.0;
    auto c_old = [&](int i, int r, int j) { return n + 6 * i + 3 * r + j; };
    auto c_new = [&](int i, int r, int j) { return n + 4 * i + 2 * r + j; };
    const int d_old = n + 6 * n, d_new = n + 4 * n;
    for (int r = 0; r < 2; ++r)
      for (int j = 0; j < 3; ++j) J(d_new + 3 * r + j, d_old + 3 * r + j) = 1.0;
    for (int i = 0; i < n; ++i) {
      const double l = old.lambda[i];
      for (int r = 0; r < 2; ++r) {
        J(c_new(i, r, 0), c_old(i, r, 0)) = 1.0;
        J(c_new(i, r, 1), c_old(i, r, 1)) = 1.0;
        // C_i(r, 0) - lambda_i C_i(r, 2) and D(r, 0) + lambda_i C_i(r, 2); d lambda / d log lambda = lambda.
        J(c_new(i, r, 0), c_old(i, r, 2)) = -l;
        J(c_new(i, r, 0), i) = -l * old.c[i](r, 2);
        J(d_new + 3 * r, c_old(i, r, 2)) = l;
        J(d_new + 3 * r, i) = l * old.c[i](r, 2);
      }
    }
    for (int q = 0; q < lags_new; ++q) J(d_new + 6 + q, d_old + 6) = 1.0;  // Both from the one lag.
    for (int q = 0; q < terms; ++q) J(d_new + 6 + lags_new + q, d_old + 6 + (nl ? 1 : 0) + q) = 1.0;
  }
  return p;
}

void AddedMassCoefficients(double hddot, double alphaddot, double velocity, double semichord,
                           double elastic_axis, double* cl, double* cm) {
  const double b = semichord, a = elastic_axis, u2 = velocity * velocity;
  *cl = M_PI * b * (hddot - b * a * alphaddot) / u2;
  *cm = M_PI * (b * a * hddot - b * b * (0.125 + a * a) * alphaddot) / (2.0 * u2);
}

ReducedRecord ReduceRecord(const std::vector<double>& alpha, const std::vector<double>& hdot,
                           const std::vector<double>& alphadot, const std::vector<double>& hddot,
                           const std::vector<double>& alphaddot, const std::vector<double>& cl,
                           const std::vector<double>& cm, double velocity, double dt,
                           double semichord, double elastic_axis) {
  LCOKIT_CHECK(velocity > 0.0 && dt > 0.0 && semichord > 0.0);
  const std::size_t n = alpha.size();
  LCOKIT_CHECK(hdot.size() == n && alphadot.size() == n && hddot.size() == n &&
               alphaddot.size() == n && cl.size() == n && cm.size() == n);
  const double b = semichord, U = velocity;
  ReducedRecord r;
  r.ds = U * dt / b;
  for (std::size_t k = 0; k < n; ++k) {
    r.u.emplace_back(alpha[k], hdot[k] / U, b * alphadot[k] / U);
    // d/ds = (b / U) d/dt.
    r.du.emplace_back(b * alphadot[k] / U, b * hddot[k] / (U * U), b * b * alphaddot[k] / (U * U));
    double cla, cma;
    AddedMassCoefficients(hddot[k], alphaddot[k], U, b, elastic_axis, &cla, &cma);
    r.cl_added.push_back(cla);
    r.cm_added.push_back(cma);
    r.cl.push_back(cl[k] - cla);
    r.cm.push_back(cm[k] - cma);
  }
  return r;
}

void SimulateReduced(const RomParameters& p, double elastic_axis, const ReducedRecord& r,
                     std::vector<double>* cl, std::vector<double>* cm) {
  std::vector<Eigen::Matrix<double, 2, 3>> c(p.c.begin(), p.c.end());
  const bool nl = p.structure == RomStructure::kNonlinear;
  std::vector<double> clp = nl ? p.cl_poly : std::vector<double>(kRomPowers.size(), 0.0);
  std::vector<double> cmp = nl ? p.cm_poly : std::vector<double>(kRomPowers.size(), 0.0);
  for (std::size_t q = 0; nl && q < kRomPowers.size(); ++q) {
    if (!p.cl_used[q]) clp[q] = 0.0;
    if (!p.cm_used[q]) cmp[q] = 0.0;
  }
  SimulateReduced<double>(p.lambda, c, p.d, nl, p.has_phi_cl() ? p.lambda_phi : 1.0,
                          p.has_phi_cm() ? p.lambda_phi_cm : 1.0, clp, cmp, elastic_axis, r, cl, cm);
}

FrequencyPoint FrequencyResponse(const RomParameters& p, double a, double k) {
  const std::complex<double> ik(0.0, k);
  Eigen::Matrix<std::complex<double>, 2, 3> g = p.d.cast<std::complex<double>>();
  for (int i = 0; i < p.order(); ++i) g += p.c[i].cast<std::complex<double>>() * (p.lambda[i] / (ik + p.lambda[i]));
  FrequencyPoint f;
  f.k = k;
  // Pitch: u = (1, 0, i k); plunge per h/b: u = (0, i k, 0). Added mass as AddedMassCoefficients.
  f.cl_pitch = g(0, 0) + g(0, 2) * ik + M_PI * a * k * k;
  f.cm_pitch = g(1, 0) + g(1, 2) * ik + 0.5 * M_PI * (0.125 + a * a) * k * k;
  f.cl_plunge = g(0, 1) * ik - M_PI * k * k;
  f.cm_plunge = g(1, 1) * ik - 0.5 * M_PI * a * k * k;
  return f;
}

FrequencyPoint TheodorsenFrequencyResponse(double a, double k, bool jones) {
  const std::complex<double> ik(0.0, k);
  const std::complex<double> c = jones ? JonesTheodorsenFunction(k) : TheodorsenFunction(k);
  FrequencyPoint f;
  f.k = k;
  const std::complex<double> q_pitch = 1.0 + ik * (0.5 - a);
  f.cl_pitch = M_PI * a * k * k + M_PI * ik + 2.0 * M_PI * c * q_pitch;
  f.cm_pitch = 0.5 * M_PI * k * k * (0.125 + a * a) - 0.5 * M_PI * (0.5 - a) * ik + M_PI * (a + 0.5) * c * q_pitch;
  f.cl_plunge = -M_PI * k * k + 2.0 * M_PI * c * ik;
  f.cm_plunge = -0.5 * M_PI * a * k * k + M_PI * (a + 0.5) * c * ik;
  return f;
}

double StaticLiftSlope(const RomParameters& p) {
  double s = p.d(0, 0);
  for (const auto& ci : p.c) s += ci(0, 0);
  return s;
}

RomAeroModel::RomAeroModel(RomFile rom, const SectionFlow& section, std::string label,
                           const std::string& where)
    : rom_(std::move(rom)), p_(rom_.parameters), s_(section), label_(std::move(label)) {
  const std::string problem = p_.Problem();
  if (!problem.empty()) throw InputError(where, problem);
  if (std::abs(rom_.section.elastic_axis - s_.elastic_axis) > 1e-9 * std::max(1.0, std::abs(s_.elastic_axis)))
    throw InputError(where, fmt::format("the ROM's moment is about a = {} but the case's elastic axis is a = {}",
                                        rom_.section.elastic_axis, s_.elastic_axis));
  if (!(s_.semichord > 0.0) || !(s_.span > 0.0) || !(s_.density > 0.0))
    throw InputError(where, "semichord, span and density must be positive");
  added_mass_ = TheodorsenBase(s_).AddedMassMatrix();
  if (p_.structure == RomStructure::kLinear) {
    p_.cl_poly.assign(kRomPowers.size(), 0.0);
    p_.cm_poly.assign(kRomPowers.size(), 0.0);
    p_.cl_used.assign(kRomPowers.size(), false);
    p_.cm_used.assign(kRomPowers.size(), false);
  }
}

void RomAeroModel::SteadyStates(const Motion& m, double velocity, double* x) const {
  const double b = s_.semichord;
  for (int i = 0; i < p_.order(); ++i) {
    x[kRomLagInputs * i] = m.alpha;
    x[kRomLagInputs * i + 1] = m.hdot;
  }
  const double w =
      velocity > 0.0 ? m.alpha + (m.hdot + (0.5 - s_.elastic_axis) * b * m.alphadot) / velocity : m.alpha;
  for (int k = kRomLagInputs * p_.order(); k < p_.num_states(); ++k) x[k] = w;  // phi_cl, phi_cm.
}

std::shared_ptr<const RomAeroModel> LoadRomAeroModel(const std::filesystem::path& path,
                                                     const SectionFlow& section,
                                                     const std::string& where) {
  if (path.empty()) throw InputError(where, "rom: needs a model file (rom:FILE.rom.json)");
  if (!std::filesystem::exists(path)) throw InputError(where, "no ROM file " + path.string());
  return std::make_shared<RomAeroModel>(ReadRom(path), section, "rom:" + path.string(), where);
}

}  // namespace lcokit::aero
