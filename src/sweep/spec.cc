// The sweep spec: reading and checking it, the Monte Carlo design and each point's inputs.
#include "lcokit/sweep/spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "lcokit/config/setup.h"
#include "lcokit/config/toml_reading.h"
#include "lcokit/core/checkpoint_file.h"
#include "lcokit/core/error.h"
#include "lcokit/core/version.h"

namespace lcokit::sweep {
namespace {

using config::toml_reading::CheckKeys;
using config::toml_reading::NumberOf;
using config::toml_reading::NumbersOf;
using config::toml_reading::TextOf;
using config::toml_reading::TextsOf;
using config::toml_reading::Where;

std::string ReadAll(const std::filesystem::path& path, const std::string& where, const std::string& what) {
  if (std::filesystem::is_directory(path)) throw InputError(where, path.string() + " is a folder, not " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, "cannot read " + what + " " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A path given in the spec: relative to the spec's folder, else (if that does not exist) to the
// working folder.
std::filesystem::path Resolve(const std::filesystem::path& spec, const std::string& given) {
  const std::filesystem::path p(given);
  if (p.is_absolute()) return p;
  const std::filesystem::path beside = (spec.parent_path() / p).lexically_normal();
  if (std::filesystem::exists(beside) || std::filesystem::exists(p) == false) return beside;
  return p;
}

// Uniform in (0, 1) from 64 random bits (the top 53), never 0 or 1: the same on every platform
// (std::uniform_real_distribution is not).
double Unit(std::uint64_t bits) { return ((bits >> 11) + 0.5) * 0x1.0p-53; }

// An engine for (seed, stream): a point's sample row, or a dimension's permutation.
std::mt19937_64 Engine(std::uint64_t seed, std::uint64_t stream, std::uint64_t salt) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32),
                    static_cast<std::uint32_t>(salt)};
  return std::mt19937_64(seq);
}

// Bounded integer in [0, n) without std::uniform_int_distribution's platform dependence
// (rejection of the biased top).
std::uint64_t Below(std::mt19937_64& g, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do x = g(); while (x >= limit);
  return x % n;
}

double NormalQuantile(double u) {
  static const boost::math::normal_distribution<double> standard(0.0, 1.0);
  return boost::math::quantile(standard, u);
}
double NormalCdf(double x) {
  static const boost::math::normal_distribution<double> standard(0.0, 1.0);
  return boost::math::cdf(standard, x);
}

// A factor's value(s) from its uniforms (or its nominal value(s) when `u` is null).
std::vector<double> ValuesOf(const Factor& f, const double* u) {
  switch (f.kind) {
    case Factor::Kind::kGrid:
      break;
    case Factor::Kind::kNormal: {
      if (u == nullptr) return {std::clamp(f.mean, f.low, f.high)};
      // Truncated: the quantile of u within [F(low), F(high)].
      const double a = std::isfinite(f.low) ? NormalCdf((f.low - f.mean) / f.std) : 0.0;
      const double b = std::isfinite(f.high) ? NormalCdf((f.high - f.mean) / f.std) : 1.0;
      return {std::clamp(f.mean + f.std * NormalQuantile(a + (b - a) * u[0]), f.low, f.high)};
    }
    case Factor::Kind::kLognormal:
      if (u == nullptr) return {std::exp(f.mu + 0.5 * f.sigma * f.sigma)};
      return {std::exp(f.mu + f.sigma * NormalQuantile(u[0]))};
    case Factor::Kind::kUniform:
      if (u == nullptr) return {0.5 * (f.low + f.high)};
      return {f.low + (f.high - f.low) * u[0]};
    case Factor::Kind::kCorrelatedNormal: {
      Eigen::VectorXd z = Eigen::VectorXd::Zero(f.mvn_mean.size());
      if (u != nullptr) {
        for (int i = 0; i < z.size(); ++i) z(i) = NormalQuantile(u[i]);
      }
      const Eigen::VectorXd x = f.mvn_mean + f.mvn_factor * z;
      return {x.data(), x.data() + x.size()};
    }
  }
  LCOKIT_CHECK_MSG(false, "ValuesOf: a grid factor has no distribution");
  return {};
}

std::string Number(double v) { return fmt::format("{:.17g}", v); }

// The overrides that set a factor to `values`.
void AddOverrides(const Factor& f, const std::vector<double>& values, std::vector<config::Override>* out) {
  if (f.kind != Factor::Kind::kCorrelatedNormal) {
    out->push_back(config::Override::Number(f.key, values[0], fmt::format("{} ({})", f.where, f.key)));
    return;
  }
  std::string normalized;
  for (std::size_t i = 1; i < values.size(); ++i) normalized += (i > 1 ? ", " : "") + Number(values[i]);
  out->emplace_back(fmt::format("{}={{ k0 = {}, normalized = [{}] }}", f.key, Number(values[0]), normalized),
                    fmt::format("{} ({})", f.where, f.key));
}

// The cam polynomial's correlated normal from `lco fit-cam`'s fit.json.
void ReadFitCam(const std::filesystem::path& file, const std::string& where, Factor* f) {
  const std::string text = ReadAll(file, where + ".file", "the fit-cam result");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ".file", file.string() + " is not JSON: " + e.what());
  }
  const nlohmann::json& fit = j.contains("fit") ? j["fit"] : j;
  for (const char* key : {"k0", "normalized", "k0_standard_error", "normalized_standard_errors", "correlation"}) {
    if (!fit.contains(key))
      throw InputError(where + ".file", fmt::format("{} has no \"{}\": not a fit.json of lco fit-cam", file.string(), key));
  }
  if (!fit.value("covariance_ok", false))
    throw InputError(where + ".file", file.string() + ": the fit has no covariance (covariance_ok is false)");
  const std::vector<double> c = fit["normalized"].get<std::vector<double>>();
  const std::vector<double> ce = fit["normalized_standard_errors"].get<std::vector<double>>();
  const auto corr = fit["correlation"].get<std::vector<std::vector<double>>>();
  const int n = static_cast<int>(c.size()) + 1;
  if (static_cast<int>(ce.size()) + 1 != n || static_cast<int>(corr.size()) != n)
    throw InputError(where + ".file", file.string() + ": the standard errors and correlation do not match the coefficients");
  Eigen::VectorXd mean(n), se(n);
  mean(0) = fit["k0"].get<double>();
  se(0) = fit["k0_standard_error"].get<double>();
  for (int i = 1; i < n; ++i) mean(i) = c[i - 1], se(i) = ce[i - 1];
  Eigen::MatrixXd cov(n, n);
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(corr[i].size()) != n)
      throw InputError(where + ".file", file.string() + ": the correlation matrix is not square");
    for (int k = 0; k < n; ++k) cov(i, k) = se(i) * se(k) * corr[i][k];
  }
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success || !cov.allFinite())
    throw InputError(where + ".file", file.string() + ": the covariance is not positive definite");
  f->mvn_mean = mean;
  f->mvn_factor = llt.matrixL();
  f->names = {f->key + ".k0"};
  for (int i = 1; i < n; ++i) f->names.push_back(fmt::format("{}.normalized[{}]", f->key, i));
}

Factor ReadFactor(const toml::table& t, const std::filesystem::path& source, int index, std::string* extra_hash) {
  const std::string prefix = fmt::format("factor[{}].", index + 1);
  CheckKeys(t, {"key", "values", "from", "to", "step", "count", "distribution", "mean", "std", "mu", "sigma", "min",
                "max", "file"},
            source, prefix);
  Factor f;
  f.where = Where(source, prefix.substr(0, prefix.size() - 1));
  const std::string distribution = TextOf(t, "distribution", "", source, prefix);
  f.key = TextOf(t, "key", distribution == "fit-cam" ? "structure.pitch_stiffness" : "", source, prefix);
  if (f.key.empty()) throw InputError(Where(source, prefix + "key"), "required: the case key the factor sets");
  f.names = {f.key};
  auto need = [&](const char* key) {
    if (!t.contains(key))
      throw InputError(Where(source, prefix + key), fmt::format("required for distribution \"{}\"", distribution));
    return NumberOf(t, key, 0.0, source, prefix);
  };
  auto positive = [&](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(Where(source, prefix + key), fmt::format("{} must be > 0", v));
  };
  if (distribution.empty()) {
    f.kind = Factor::Kind::kGrid;
    f.values = NumbersOf(t, "values", source, prefix);
    if (f.values.empty()) {
      if (!t.contains("from") || !t.contains("to"))
        throw InputError(f.where, "a grid factor needs values = [...] or from/to with step or count "
                                  "(a random one: distribution = normal | lognormal | uniform | fit-cam)");
      const double a = NumberOf(t, "from", 0.0, source, prefix), b = NumberOf(t, "to", 0.0, source, prefix);
      if (t.contains("count")) {
        const double n = NumberOf(t, "count", 0.0, source, prefix);
        if (!(n >= 1.0 && n <= 1e6 && n == std::floor(n)))
          throw InputError(Where(source, prefix + "count"), fmt::format("{} is not a whole number in [1, 1e6]", n));
        for (int i = 0; i < n; ++i) f.values.push_back(n == 1 ? a : a + (b - a) * i / (n - 1.0));
      } else {
        const double h = NumberOf(t, "step", 0.0, source, prefix);
        if (!(h > 0.0) || (b - a) / h > 1e6)
          throw InputError(Where(source, prefix + "step"), fmt::format("{} must be > 0 (and give at most 1e6 values)", h));
        if (b < a) throw InputError(Where(source, prefix + "to"), fmt::format("{} is below from = {}", b, a));
        for (int i = 0; a + i * h <= b + 1e-9 * h; ++i) f.values.push_back(a + i * h);
      }
    }
    for (double v : f.values) {
      if (!std::isfinite(v)) throw InputError(Where(source, prefix + "values"), fmt::format("{} is not a finite number", v));
    }
  } else if (distribution == "normal" || distribution == "truncated-normal") {
    f.kind = Factor::Kind::kNormal;
    f.mean = need("mean");
    f.std = need("std");
    positive("std", f.std);
    f.low = NumberOf(t, "min", -HUGE_VAL, source, prefix);
    f.high = NumberOf(t, "max", HUGE_VAL, source, prefix);
    if (distribution == "truncated-normal" && !t.contains("min") && !t.contains("max"))
      throw InputError(f.where, "a truncated-normal factor needs min and/or max");
    if (!(f.low < f.high)) throw InputError(Where(source, prefix + "max"), fmt::format("{} must be above min = {}", f.high, f.low));
  } else if (distribution == "lognormal") {
    f.kind = Factor::Kind::kLognormal;
    if (t.contains("mu") || t.contains("sigma")) {
      f.mu = need("mu");
      f.sigma = need("sigma");
      positive("sigma", f.sigma);
    } else {
      const double m = need("mean"), s = need("std");
      positive("mean", m);
      positive("std", s);
      f.sigma = std::sqrt(std::log1p((s / m) * (s / m)));
      f.mu = std::log(m) - 0.5 * f.sigma * f.sigma;
    }
  } else if (distribution == "uniform") {
    f.kind = Factor::Kind::kUniform;
    f.low = need("min");
    f.high = need("max");
    if (!(f.low < f.high) || !std::isfinite(f.high - f.low))
      throw InputError(Where(source, prefix + "max"), fmt::format("{} must be above min = {}", f.high, f.low));
  } else if (distribution == "fit-cam") {
    f.kind = Factor::Kind::kCorrelatedNormal;
    const std::string file = TextOf(t, "file", "", source, prefix);
    if (file.empty()) throw InputError(Where(source, prefix + "file"), "required: the fit.json of lco fit-cam");
    const std::filesystem::path path = Resolve(source, file);
    ReadFitCam(path, Where(source, prefix.substr(0, prefix.size() - 1)), &f);
    *extra_hash += ReadAll(path, Where(source, prefix + "file"), "the fit-cam result");
  } else {
    throw InputError(Where(source, prefix + "distribution"),
                     fmt::format("\"{}\" is not one of normal, truncated-normal, lognormal, uniform, fit-cam", distribution));
  }
  return f;
}

Requirement ReadRequirement(const toml::table& t, const std::filesystem::path& source, int index) {
  const std::string prefix = fmt::format("requirement[{}].", index + 1);
  CheckKeys(t, {"name", "output", "min", "max", "when_empty"}, source, prefix);
  Requirement r;
  r.output = TextOf(t, "output", "", source, prefix);
  if (r.output.empty()) throw InputError(Where(source, prefix + "output"), "required: the output judged");
  r.name = TextOf(t, "name", r.output, source, prefix);
  if (t.contains("min")) r.min = NumberOf(t, "min", 0.0, source, prefix);
  if (t.contains("max")) r.max = NumberOf(t, "max", 0.0, source, prefix);
  if (!r.min && !r.max) throw InputError(Where(source, prefix.substr(0, prefix.size() - 1)), "needs min and/or max");
  const std::string empty = TextOf(t, "when_empty", "fail", source, prefix);
  if (empty != "pass" && empty != "fail")
    throw InputError(Where(source, prefix + "when_empty"), fmt::format("\"{}\" is not pass or fail", empty));
  r.pass_when_empty = empty == "pass";
  return r;
}

// The outputs an analysis gives (for the requirements).
std::vector<std::string> OutputsOf(Analysis a) {
  if (a == Analysis::kBranch)
    return {"fold_velocity_m_s", "hopf_velocity_m_s", "max_pitch_amplitude_rad", "max_plunge_amplitude_m",
            "fold_count", "stable_lco_min_velocity_m_s", "equilibrium_stable"};
  return {"lco", "pitch_amplitude_rad", "plunge_amplitude_m", "pitch_rate_amplitude_rad_s",
          "plunge_rate_amplitude_m_s", "pitch_mean_rad", "plunge_mean_m", "frequency_hz", "frequency_psd_hz",
          "second_harmonic_ratio", "third_harmonic_ratio", "growth_per_cycle", "pitch_peak_rad", "plunge_peak_m"};
}

// [analysis]: the options of the analysis, named as its command's flags ('_' or '-').
void ReadAnalysis(const toml::table* t, const std::filesystem::path& source, SweepSpec* s) {
  if (t == nullptr) {
    if (s->analysis == Analysis::kBranch) throw InputError(Where(source, "analysis"), "required for branch: from and to");
    return;
  }
  toml::table a;
  for (const auto& [k, v] : *t) {
    std::string key(k.str());
    std::replace(key.begin(), key.end(), '_', '-');
    a.insert(key, v);
  }
  const std::string p = "analysis.";
  auto word = [&](const char* flag, const char* case_key) {
    const std::string v = TextOf(a, flag, "", source, p);
    if (!v.empty()) s->overrides.push_back(config::Override::Word(case_key, v, Where(source, p + flag)));
  };
  auto number = [&](const char* flag, const char* case_key) {
    if (a.contains(flag))
      s->overrides.push_back(config::Override::Number(case_key, NumberOf(a, flag, 0.0, source, p), Where(source, p + flag)));
  };
  for (const std::string& set : TextsOf(a, "set", source, p))
    s->overrides.push_back(config::Override(set, Where(source, p + "set " + set.substr(0, set.find('=')))));
  word("aero", "aero.model");
  word("structure", "simulation.structure");
  word("damping", "simulation.damping");
  if (s->analysis == Analysis::kBranch) {
    CheckKeys(a, {"from", "to", "aero", "structure", "damping", "set", "harmonics", "samples", "seeds", "seed-alpha0",
                  "seed-h0", "seed-t-end", "check-marching", "envelope-points"},
              source, p);
    hb::BifurcationStudyOptions& b = s->branch;
    if (!a.contains("from") || !a.contains("to"))
      throw InputError(Where(source, "analysis"), "branch needs from and to (the velocity range, m/s)");
    b.from = NumberOf(a, "from", 0.0, source, p);
    b.to = NumberOf(a, "to", 0.0, source, p);
    if (!(b.from >= 0.0)) throw InputError(Where(source, p + "from"), fmt::format("{}: a velocity must be >= 0", b.from));
    b.harmonics = static_cast<int>(NumberOf(a, "harmonics", b.harmonics, source, p));
    b.time_samples = static_cast<int>(NumberOf(a, "samples", b.time_samples, source, p));
    b.seeds = static_cast<int>(NumberOf(a, "seeds", b.seeds, source, p));
    b.seed_alpha0 = NumberOf(a, "seed-alpha0", b.seed_alpha0, source, p);
    b.seed_h0 = NumberOf(a, "seed-h0", b.seed_h0, source, p);
    b.seed_t_end = NumberOf(a, "seed-t-end", b.seed_t_end, source, p);
    b.check_marching = static_cast<int>(NumberOf(a, "check-marching", b.check_marching, source, p));
    try {
      b.Validate();
    } catch (const InputError& e) {
      std::string flag = e.where();
      if (flag.rfind("--", 0) == 0) flag = flag.substr(2);
      throw InputError(Where(source, p + flag), e.complaint());
    }
    const double n = NumberOf(a, "envelope-points", s->envelope_points, source, p);
    if (!(n >= 2 && n <= 10000 && n == std::floor(n)))
      throw InputError(Where(source, p + "envelope-points"), fmt::format("{} is not a whole number in [2, 10000]", n));
    s->envelope_points = static_cast<int>(n);
  } else {
    if (s->analysis == Analysis::kCouple) {
      CheckKeys(a, {"velocity", "model", "structure", "damping", "set", "h0", "alpha0", "t-end"}, source, p);
      s->couple_model = TextOf(a, "model", s->couple_model, source, p);
      s->overrides.push_back(config::CoupledModelOverride(s->couple_model, Where(source, p + "model")));
    } else {
      CheckKeys(a, {"velocity", "aero", "structure", "damping", "integrator", "set", "h0", "alpha0", "t-end"}, source, p);
    }
    word("integrator", "simulation.integrator");
    number("velocity", "flow.velocity");
    number("h0", "simulation.h0");
    number("alpha0", "simulation.alpha0");
    number("t-end", "simulation.t_end");
  }
}

}  // namespace

std::string ToString(Analysis a) {
  switch (a) {
    case Analysis::kBranch: return "branch";
    case Analysis::kSimulate: return "simulate";
    case Analysis::kCouple: return "couple";
  }
  return "?";
}
std::string ToString(Design d) {
  switch (d) {
    case Design::kRandom: return "random";
    case Design::kLatinHypercube: return "lhs";
    case Design::kSobol: return "sobol";
  }
  return "?";
}

int Factor::dimensions() const {
  if (kind == Kind::kGrid) return 0;
  if (kind == Kind::kCorrelatedNormal) return static_cast<int>(mvn_mean.size());
  return 1;
}

std::int64_t SweepSpec::grid_points() const {
  std::int64_t n = 1;
  for (const Factor& f : factors) {
    if (!f.random()) n *= static_cast<std::int64_t>(f.values.size());
  }
  return n;
}

std::vector<std::string> SweepSpec::input_names() const {
  std::vector<std::string> names;
  for (const Factor& f : factors) names.insert(names.end(), f.names.begin(), f.names.end());
  return names;
}

Eigen::MatrixXd DesignUniforms(Design design, std::int64_t rows, int dimensions, std::uint64_t seed) {
  Eigen::MatrixXd u(rows, dimensions);
  if (rows == 0 || dimensions == 0) return u;
  switch (design) {
    case Design::kRandom:
      for (std::int64_t j = 0; j < rows; ++j) {
        std::mt19937_64 g = Engine(seed, static_cast<std::uint64_t>(j), 1);
        for (int d = 0; d < dimensions; ++d) u(j, d) = Unit(g());
      }
      break;
    case Design::kLatinHypercube:
      // Each dimension: a permutation of the rows' strata, a uniform position within each.
      for (int d = 0; d < dimensions; ++d) {
        std::mt19937_64 g = Engine(seed, static_cast<std::uint64_t>(d), 2);
        std::vector<std::int64_t> stratum(rows);
        for (std::int64_t j = 0; j < rows; ++j) stratum[j] = j;
        for (std::int64_t j = rows - 1; j > 0; --j) std::swap(stratum[j], stratum[Below(g, j + 1)]);
        for (std::int64_t j = 0; j < rows; ++j) u(j, d) = (stratum[j] + Unit(g())) / static_cast<double>(rows);
      }
      break;
    case Design::kSobol: {
      // Joe-Kuo direction numbers (Boost), the origin skipped, randomised by a shift per dimension
      // (Cranley-Patterson rotation) fixed by the seed.
      boost::random::sobol sobol(dimensions);
      sobol.discard(dimensions);  // The first point is the origin.
      std::mt19937_64 g = Engine(seed, 0, 3);
      std::vector<double> shift(dimensions);
      for (int d = 0; d < dimensions; ++d) shift[d] = Unit(g());
      for (std::int64_t j = 0; j < rows; ++j) {
        for (int d = 0; d < dimensions; ++d) {
          // boost::random::sobol gives 64-bit integers: the point's coordinate times 2^64.
          static_assert(boost::random::sobol::max() == UINT64_MAX);
          const double x = static_cast<double>(sobol()) * 0x1.0p-64 + shift[d];
          u(j, d) = std::clamp(x - std::floor(x), 0x1.0p-60, 1.0 - 0x1.0p-53);
        }
      }
      break;
    }
  }
  return u;
}

SweepSpec ReadSweepSpec(const std::filesystem::path& path) {
  const std::string text = ReadAll(path, path.string(), "the sweep spec");
  const toml::table root = config::toml_reading::Parse(text, path);
  CheckKeys(root, {"sweep", "analysis", "factor", "requirement"}, path, "");
  const toml::table* sweep = root.get_as<toml::table>("sweep");
  if (sweep == nullptr) throw InputError(Where(path, "sweep"), "required table is missing");
  CheckKeys(*sweep, {"name", "case", "analysis", "samples", "seed", "design"}, path, "sweep.");
  SweepSpec s;
  s.path = path;
  s.text = text;
  s.name = TextOf(*sweep, "name", path.stem().string(), path, "sweep.");
  const std::string case_text = TextOf(*sweep, "case", "", path, "sweep.");
  if (case_text.empty()) throw InputError(Where(path, "sweep.case"), "required key is missing (the case file)");
  s.case_path = Resolve(path, case_text);
  if (!std::filesystem::exists(s.case_path))
    throw InputError(Where(path, "sweep.case"), fmt::format("no case file {}", s.case_path.string()));
  s.case_text = ReadAll(s.case_path, Where(path, "sweep.case"), "the case file");
  const std::string analysis = TextOf(*sweep, "analysis", "branch", path, "sweep.");
  if (analysis == "branch") s.analysis = Analysis::kBranch;
  else if (analysis == "simulate") s.analysis = Analysis::kSimulate;
  else if (analysis == "couple") s.analysis = Analysis::kCouple;
  else throw InputError(Where(path, "sweep.analysis"), fmt::format("\"{}\" is not branch, simulate or couple", analysis));
  const double samples = NumberOf(*sweep, "samples", 0.0, path, "sweep.");
  if (!(samples >= 0 && samples <= 1e7 && samples == std::floor(samples)))
    throw InputError(Where(path, "sweep.samples"), fmt::format("{} is not a whole number in [0, 1e7]", samples));
  s.samples = static_cast<int>(samples);
  const double seed = NumberOf(*sweep, "seed", 1.0, path, "sweep.");
  if (!(seed >= 0 && seed < 9e15 && seed == std::floor(seed)))
    throw InputError(Where(path, "sweep.seed"), fmt::format("{} is not a whole number >= 0", seed));
  s.seed = static_cast<std::uint64_t>(seed);
  const std::string design = TextOf(*sweep, "design", "lhs", path, "sweep.");
  if (design == "random") s.design = Design::kRandom;
  else if (design == "lhs") s.design = Design::kLatinHypercube;
  else if (design == "sobol") s.design = Design::kSobol;
  else throw InputError(Where(path, "sweep.design"), fmt::format("\"{}\" is not random, lhs or sobol", design));

  ReadAnalysis(root.get_as<toml::table>("analysis"), path, &s);
  std::string extra_hash;
  if (const toml::node* n = root.get("factor")) {
    const toml::array* a = n->as_array();
    if (a == nullptr) throw InputError(Where(path, "factor"), "must be [[factor]] tables");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::table* t = (*a)[i].as_table();
      if (t == nullptr) throw InputError(Where(path, "factor"), "must be [[factor]] tables");
      s.factors.push_back(ReadFactor(*t, path, static_cast<int>(i), &extra_hash));
    }
  }
  for (std::size_t i = 0; i < s.factors.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (s.factors[i].key == s.factors[k].key)
        throw InputError(s.factors[i].where + ".key", fmt::format("\"{}\" is already set by factor[{}]", s.factors[i].key, k + 1));
    }
  }
  if (const toml::node* n = root.get("requirement")) {
    const toml::array* a = n->as_array();
    if (a == nullptr) throw InputError(Where(path, "requirement"), "must be [[requirement]] tables");
    const std::vector<std::string> outputs = OutputsOf(s.analysis);
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::table* t = (*a)[i].as_table();
      if (t == nullptr) throw InputError(Where(path, "requirement"), "must be [[requirement]] tables");
      Requirement r = ReadRequirement(*t, path, static_cast<int>(i));
      if (std::find(outputs.begin(), outputs.end(), r.output) == outputs.end()) {
        std::string list;
        for (const auto& o : outputs) list += (list.empty() ? "" : ", ") + o;
        throw InputError(Where(path, fmt::format("requirement[{}].output", i + 1)),
                         fmt::format("\"{}\" is not an output of {} (outputs: {})", r.output, analysis, list));
      }
      s.requirements.push_back(std::move(r));
    }
  }
  if (s.total_points() > 100000000)
    throw InputError(Where(path, "factor"), fmt::format("{} points: at most 1e8", s.total_points()));
  int dimensions = 0;
  for (const Factor& f : s.factors) dimensions += f.dimensions();
  if (s.samples > 0 && dimensions == 0)
    throw InputError(Where(path, "sweep.samples"), fmt::format("{} samples but no random factor", s.samples));
  s.uniforms = DesignUniforms(s.design, s.samples, dimensions, s.seed);

  // Every factor's key is checked at the nominal point: the case must be valid there.
  {
    PointInputs nominal;
    nominal.overrides = s.overrides;
    for (const Factor& f : s.factors) {
      std::vector<double> v = f.random() ? ValuesOf(f, nullptr) : std::vector<double>{f.values.front()};
      AddOverrides(f, v, &nominal.overrides);
    }
    const config::Case c = config::ParseCase(s.case_text, s.case_path.string(), nominal.overrides);
    if (c.aero.uses_rom()) {
      extra_hash += ReadAll(c.aero.rom_path, Where(path, "analysis.aero"), "the ROM file");
    }
  }
  s.fingerprint.Add("lcokit", Version());
  s.fingerprint.AddHash("spec", text).AddHash("case", s.case_text).AddHash("files", extra_hash);
  return s;
}

PointInputs InputsOf(const SweepSpec& s, std::int64_t index) {
  LCOKIT_CHECK(index >= 0 && index < s.total_points());
  const std::int64_t per = s.samples_per_grid_point();
  std::int64_t grid = index / per;
  const std::int64_t sample = index % per;
  // The grid index in mixed radix, the last grid factor fastest.
  std::vector<std::int64_t> level(s.factors.size(), 0);
  for (int i = static_cast<int>(s.factors.size()) - 1; i >= 0; --i) {
    if (s.factors[i].random()) continue;
    const std::int64_t n = static_cast<std::int64_t>(s.factors[i].values.size());
    level[i] = grid % n;
    grid /= n;
  }
  PointInputs p;
  p.overrides = s.overrides;
  int column = 0;
  for (std::size_t i = 0; i < s.factors.size(); ++i) {
    const Factor& f = s.factors[i];
    std::vector<double> v;
    if (!f.random()) {
      v = {f.values[level[i]]};
    } else {
      if (s.samples == 0) {
        v = ValuesOf(f, nullptr);
      } else {
        std::vector<double> u(f.dimensions());
        for (int d = 0; d < f.dimensions(); ++d) u[d] = s.uniforms(sample, column + d);
        v = ValuesOf(f, u.data());
      }
      column += f.dimensions();
    }
    for (std::size_t k = 0; k < v.size(); ++k) p.values[f.names[k]] = v[k];
    AddOverrides(f, v, &p.overrides);
  }
  return p;
}

}  // namespace lcokit::sweep
