#include "lcokit/rom/rom_fit.h"

#include <ceres/ceres.h>
#include <nlopt.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "lcokit/core/checkpoint_file.h"
#include "lcokit/core/error.h"
#include "lcokit/core/version.h"

namespace lcokit::rom {

using aero::ReducedRecord;
using aero::RomParameters;
using aero::RomStructure;

namespace fs = std::filesystem;

std::string RoleOf(const Dataset& d) {
  const nlohmann::json& s = d.manifest.signal;
  return s.is_object() && s.contains("role") && s["role"].is_string() ? s["role"].get<std::string>() : "training";
}

std::string NameOf(const Dataset& d) { return d.dir.filename().string(); }

std::vector<Dataset> ReadDatasets(const std::vector<fs::path>& dirs, const std::string& role) {
  std::vector<Dataset> out;
  for (const fs::path& dir : dirs) {
    if (IsDataset(dir)) {
      out.push_back(ReadDataset(dir));
      continue;
    }
    const fs::path records = dir / "records";
    if (!fs::is_directory(records))
      throw InputError(dir.string(), "neither a dataset (dataset.json) nor a campaign folder (records/)");
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(records))
      if (IsDataset(e.path())) found.push_back(e.path());
    std::sort(found.begin(), found.end());
    std::size_t kept = 0;
    for (const fs::path& p : found) {
      Dataset d = ReadDataset(p);
      if (!role.empty() && RoleOf(d) != role) continue;
      out.push_back(std::move(d));
      ++kept;
    }
    if (kept == 0)
      throw InputError(dir.string(), role.empty() ? "the campaign has no finished records"
                                                  : "the campaign has no finished " + role + " records");
  }
  return out;
}

double Nrmse(const std::vector<double>& model, const std::vector<double>& data) {
  LCOKIT_CHECK(model.size() == data.size());
  const std::size_t n = data.size();
  if (n == 0) return 0.0;
  const double mean = std::accumulate(data.begin(), data.end(), 0.0) / n;
  double e2 = 0.0, v2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    e2 += (model[k] - data[k]) * (model[k] - data[k]);
    v2 += (data[k] - mean) * (data[k] - mean);
  }
  return v2 > 0.0 ? std::sqrt(e2 / v2) : (e2 > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
}

void RomFitOptions::Validate() const {
  if (order < 0 || order > 8) throw InputError("--order", fmt::format("{} is not in 1..8 (or auto)", order));
  if (max_order < 1 || max_order > 8) throw InputError("--max-order", fmt::format("{} is not in 1..8", max_order));
  if (max_iterations < 1) throw InputError("--max-iterations", "must be at least 1");
  if (!(tolerance >= 0.0 && tolerance < 1.0)) throw InputError("--tolerance", fmt::format("{} is not in [0, 1)", tolerance));
  if (!(pass_nrmse_cl > 0.0)) throw InputError("--max-nrmse-cl", fmt::format("{} is not positive", pass_nrmse_cl));
  if (!(pass_nrmse_cm > 0.0)) throw InputError("--max-nrmse-cm", fmt::format("{} is not positive", pass_nrmse_cm));
}

namespace {

ReducedRecord Reduce(const Dataset& d) {
  const DatasetRecord& r = d.record;
  const DatasetManifest& m = d.manifest;
  return aero::ReduceRecord(r.alpha, r.hdot, r.alphadot, r.hddot, r.alphaddot, r.cl, r.cm, m.velocity,
                            m.time_step, m.semichord, m.elastic_axis);
}

constexpr int kLag = aero::kRomLagInputs;

// The lag states of one pole over a record (N x kLag: alpha, h'/U) and the lagged downwash phi (N).
Eigen::MatrixXd LagStates(double lambda, const ReducedRecord& r) {
  const auto s = aero::internal::MakeLagStep(lambda, r.ds);
  Eigen::MatrixXd x(r.u.size(), kLag);
  Eigen::Vector3d xi = r.u.empty() ? Eigen::Vector3d::Zero() : r.u[0];
  for (std::size_t k = 0; k < r.u.size(); ++k) {
    if (k > 0) xi = s.e * xi + s.w00 * r.u[k - 1] + s.w10 * r.du[k - 1] + s.w01 * r.u[k] + s.w11 * r.du[k];
    x.row(k) = xi.head<kLag>().transpose();
  }
  return x;
}

Eigen::VectorXd PhiSeries(double lambda_phi, double a, const ReducedRecord& r) {
  const Eigen::Vector3d w(1.0, 1.0, 0.5 - a);
  const auto s = aero::internal::MakeLagStep(lambda_phi, r.ds);
  Eigen::VectorXd phi(r.u.size());
  double p = r.u.empty() ? 0.0 : w.dot(r.u[0]);
  for (std::size_t k = 0; k < r.u.size(); ++k) {
    if (k > 0)
      p = s.e * p + s.w00 * w.dot(r.u[k - 1]) + s.w10 * w.dot(r.du[k - 1]) + s.w01 * w.dot(r.u[k]) +
          s.w11 * w.dot(r.du[k]);
    phi[k] = p;
  }
  return phi;
}

// The shape of a model (what the packed parameter vector means).
struct Shape {
  int order = 1;
  RomStructure structure = RomStructure::kLinear;
  std::vector<bool> cl_used, cm_used;
  RomParameters Blank() const {
    RomParameters p;
    p.structure = structure;
    p.lambda.assign(order, 1.0);
    p.c.assign(order, Eigen::Matrix<double, 2, 3>::Zero());
    p.cl_poly.assign(aero::kRomPowers.size(), 0.0);
    p.cm_poly.assign(aero::kRomPowers.size(), 0.0);
    p.cl_used = cl_used.empty() ? std::vector<bool>(aero::kRomPowers.size(), false) : cl_used;
    p.cm_used = cm_used.empty() ? std::vector<bool>(aero::kRomPowers.size(), false) : cm_used;
    p.lambda_phi = p.lambda_phi_cm = 1.0;
    return p;
  }
  bool HasPhiCl() const { return Blank().has_phi_cl(); }
  bool HasPhiCm() const { return Blank().has_phi_cm(); }
  int Lags() const { return (HasPhiCl() ? 1 : 0) + (HasPhiCm() ? 1 : 0); }
  std::string Terms() const {
    if (structure == RomStructure::kLinear) return "linear";
    auto list = [](const std::vector<bool>& used) {
      std::string s;
      for (std::size_t q = 0; q < used.size(); ++q)
        if (used[q]) s += (s.empty() ? "" : " ") + fmt::format("phi^{}", aero::kRomPowers[q]);
      return s.empty() ? std::string("-") : s;
    };
    return "cl: " + list(cl_used) + "; cm: " + list(cm_used);
  }
};

struct Data {
  std::vector<ReducedRecord> train, holdout;
  std::vector<const Dataset*> train_sets, holdout_sets;
  double a = 0.0;
  double w_cl = 1.0, w_cm = 1.0;  // 1 / RMS of the training outputs.
  std::size_t samples = 0;
};

// Output error of one record, for Ceres.
struct OutputError {
  const ReducedRecord* r;
  Shape shape;
  double a, w_cl, w_cm;
  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const T* v = parameters[0];
    int k = 0;
    std::vector<T> lambda(shape.order);
    for (int i = 0; i < shape.order; ++i) lambda[i] = exp(v[k++]);
    std::vector<Eigen::Matrix<T, 2, 3>> c(shape.order);
    for (int i = 0; i < shape.order; ++i) {
      c[i].setConstant(T(0.0));
      for (int row = 0; row < 2; ++row)
        for (int j = 0; j < kLag; ++j) c[i](row, j) = v[k++];
    }
    Eigen::Matrix<T, 2, 3> d;
    for (int row = 0; row < 2; ++row)
      for (int j = 0; j < 3; ++j) d(row, j) = v[k++];
    const bool nl = shape.structure == RomStructure::kNonlinear;
    T lambda_phi(1.0), lambda_phi_cm(1.0);
    std::vector<T> clp(aero::kRomPowers.size(), T(0.0)), cmp(aero::kRomPowers.size(), T(0.0));
    if (nl) {
      if (shape.HasPhiCl()) lambda_phi = exp(v[k++]);
      if (shape.HasPhiCm()) lambda_phi_cm = exp(v[k++]);
      for (std::size_t q = 0; q < aero::kRomPowers.size(); ++q)
        if (shape.cl_used[q]) clp[q] = v[k++];
      for (std::size_t q = 0; q < aero::kRomPowers.size(); ++q)
        if (shape.cm_used[q]) cmp[q] = v[k++];
    }
    std::vector<T> cl, cm;
    aero::SimulateReduced<T>(lambda, c, d, nl, lambda_phi, lambda_phi_cm, clp, cmp, a, *r, &cl, &cm);
    for (std::size_t n = 0; n < cl.size(); ++n) {
      residuals[2 * n] = w_cl * (cl[n] - r->cl[n]);
      residuals[2 * n + 1] = w_cm * (cm[n] - r->cm[n]);
    }
    return true;
  }
};

struct Solved {
  RomParameters p;
  double cost = 0.0;
  bool converged = false;
  int iterations = 0;
  std::string message;
  Eigen::MatrixXd covariance;
};

constexpr double kLogLambdaMin = -6.9;  // 1e-3
constexpr double kLogLambdaMax = 3.0;   // 20

Solved Refine(const Data& data, const Shape& shape, const RomParameters& start, int max_iterations,
              double tolerance, bool covariance) {
  std::vector<double> v = start.Pack();
  for (int i = 0; i < shape.order; ++i) v[i] = std::clamp(v[i], kLogLambdaMin + 1e-6, kLogLambdaMax - 1e-6);
  // The log lambda_phi (of CL, of CM: those there are), after log lambda (n), C (2 kLag n) and D (6).
  const int lphi_index = (1 + 2 * kLag) * shape.order + 6;
  const int lags = shape.structure == RomStructure::kNonlinear ? shape.Lags() : 0;
  for (int q = 0; q < lags; ++q)
    v[lphi_index + q] = std::clamp(v[lphi_index + q], kLogLambdaMin + 1e-6, kLogLambdaMax - 1e-6);
  ceres::Problem problem;
  for (const ReducedRecord& r : data.train) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<OutputError, 8>(
        new OutputError{&r, shape, data.a, data.w_cl, data.w_cm});
    cost->AddParameterBlock(static_cast<int>(v.size()));
    cost->SetNumResiduals(static_cast<int>(2 * r.u.size()));
    problem.AddResidualBlock(cost, nullptr, v.data());
  }
  for (int i = 0; i < shape.order; ++i) {
    problem.SetParameterLowerBound(v.data(), i, kLogLambdaMin);
    problem.SetParameterUpperBound(v.data(), i, kLogLambdaMax);
  }
  for (int q = 0; q < lags; ++q) {
    problem.SetParameterLowerBound(v.data(), lphi_index + q, kLogLambdaMin);
    problem.SetParameterUpperBound(v.data(), lphi_index + q, kLogLambdaMax);
  }
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = tolerance;
  o.gradient_tolerance = 1e-2 * tolerance;
  o.parameter_tolerance = 1e-2 * tolerance;
  o.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  Solved out;
  out.p = shape.Blank();
  out.p.Unpack(v);
  out.cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.message = summary.message;
  if (covariance) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{v.data(), v.data()}};
    if (cov.Compute(blocks, &problem)) {
      const int n = static_cast<int>(v.size());
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(n, n);
      cov.GetCovarianceBlock(v.data(), v.data(), m.data());
      const double dof = std::max(1.0, 2.0 * static_cast<double>(data.samples) - n);
      out.covariance = m * (2.0 * summary.final_cost / dof);
    }
  }
  return out;
}

// Variable projection: the regressors of a model with fixed poles (and lambda_phi), stacked over
// records; C, D and the polynomial coefficients by linear least squares.
struct Regression {
  Eigen::MatrixXd gram;  // Phi^T Phi
  Eigen::VectorXd g_cl, g_cm;
  double yy_cl = 0.0, yy_cm = 0.0;
};

Regression Accumulate(const std::vector<Eigen::MatrixXd>& phis, const std::vector<ReducedRecord>& recs) {
  Regression reg;
  const int k = static_cast<int>(phis[0].cols());
  reg.gram = Eigen::MatrixXd::Zero(k, k);
  reg.g_cl = Eigen::VectorXd::Zero(k);
  reg.g_cm = Eigen::VectorXd::Zero(k);
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const Eigen::Map<const Eigen::VectorXd> cl(recs[i].cl.data(), recs[i].cl.size());
    const Eigen::Map<const Eigen::VectorXd> cm(recs[i].cm.data(), recs[i].cm.size());
    reg.gram += phis[i].transpose() * phis[i];
    reg.g_cl += phis[i].transpose() * cl;
    reg.g_cm += phis[i].transpose() * cm;
    reg.yy_cl += cl.squaredNorm();
    reg.yy_cm += cm.squaredNorm();
  }
  return reg;
}

// Solves the sub-problem of columns `cols` (separately for CL and CM: `cl_cols`, `cm_cols`);
// returns the scaled cost and the coefficients (zero outside the columns).
double SolveSubset(const Regression& reg, const std::vector<int>& cl_cols, const std::vector<int>& cm_cols,
                   double w_cl, double w_cm, Eigen::VectorXd* beta_cl, Eigen::VectorXd* beta_cm,
                   double* cost_cl = nullptr, double* cost_cm = nullptr) {
  auto solve = [&](const std::vector<int>& cols, const Eigen::VectorXd& g, double yy, Eigen::VectorXd* beta) {
    const int n = static_cast<int>(cols.size());
    Eigen::MatrixXd a(n, n);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      b[i] = g[cols[i]];
      for (int j = 0; j < n; ++j) a(i, j) = reg.gram(cols[i], cols[j]);
    }
    const double ridge = 1e-12 * a.diagonal().maxCoeff();
    a.diagonal().array() += ridge;
    const Eigen::VectorXd x = a.ldlt().solve(b);
    beta->setZero(reg.gram.rows());
    for (int i = 0; i < n; ++i) (*beta)[cols[i]] = x[i];
    return std::max(0.0, yy - b.dot(x));
  };
  const double rss_cl = solve(cl_cols, reg.g_cl, reg.yy_cl, beta_cl);
  const double rss_cm = solve(cm_cols, reg.g_cm, reg.yy_cm, beta_cm);
  if (cost_cl != nullptr) *cost_cl = 0.5 * w_cl * w_cl * rss_cl;
  if (cost_cm != nullptr) *cost_cm = 0.5 * w_cm * w_cm * rss_cm;
  return 0.5 * (w_cl * w_cl * rss_cl + w_cm * w_cm * rss_cm);
}

std::vector<double> PoleGrid() {
  std::vector<double> g;
  const int n = 15;
  for (int i = 0; i < n; ++i) g.push_back(0.01 * std::pow(400.0, i / double(n - 1)));  // 0.01 .. 4
  return g;
}

RomParameters ProjectedOptimum(const Data& data, const Shape& shape, const std::vector<double>& lambda0,
                               double lambda_phi0, double lambda_phi_cm0);

// The best pole set of `order` on the grid by variable projection, refined off the grid.
RomParameters LinearStart(const Data& data, int order) {
  const std::vector<double> grid = PoleGrid();
  const int ng = static_cast<int>(grid.size());
  std::vector<Eigen::MatrixXd> phis;
  for (const ReducedRecord& r : data.train) {
    Eigen::MatrixXd phi(r.u.size(), 3 + kLag * ng);
    for (std::size_t k = 0; k < r.u.size(); ++k) phi.block<1, 3>(k, 0) = r.u[k].transpose();
    for (int g = 0; g < ng; ++g) phi.middleCols(3 + kLag * g, kLag) = LagStates(grid[g], r);
    phis.push_back(std::move(phi));
  }
  const Regression reg = Accumulate(phis, data.train);
  auto cost_of = [&](const std::vector<int>& set, Eigen::VectorXd* bcl, Eigen::VectorXd* bcm) {
    std::vector<int> cols = {0, 1, 2};
    for (int g : set)
      for (int j = 0; j < kLag; ++j) cols.push_back(3 + kLag * g + j);
    return SolveSubset(reg, cols, cols, data.w_cl, data.w_cm, bcl, bcm);
  };
  std::vector<int> best;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd bcl, bcm;
  // Every combination up to order 3; beyond, the best of one order plus one more pole.
  std::function<void(std::vector<int>&, int)> all = [&](std::vector<int>& set, int from) {
    if (static_cast<int>(set.size()) == std::min(order, 3)) {
      const double c = cost_of(set, &bcl, &bcm);
      if (c < best_cost) best_cost = c, best = set;
      return;
    }
    for (int g = from; g < ng; ++g) {
      set.push_back(g);
      all(set, g + 1);
      set.pop_back();
    }
  };
  std::vector<int> set;
  all(set, 0);
  while (static_cast<int>(best.size()) < order) {
    std::vector<int> base = best;
    best_cost = std::numeric_limits<double>::infinity();
    for (int g = 0; g < ng; ++g) {
      if (std::find(base.begin(), base.end(), g) != base.end()) continue;
      std::vector<int> s = base;
      s.push_back(g);
      const double c = cost_of(s, &bcl, &bcm);
      if (c < best_cost) best_cost = c, best = s;
    }
  }
  Shape shape;
  shape.order = order;
  std::vector<double> lambda;
  for (int g : best) lambda.push_back(grid[g]);
  return ProjectedOptimum(data, shape, lambda, 1.0, 1.0);
}

// The model of `shape` with poles `lambda` (and the separation lags `lambda_phi` of CL and
// `lambda_phi_cm` of CM) whose C, D and polynomial coefficients are the linear least-squares
// optimum of the simulation error (variable projection); *cost its scaled cost.
RomParameters Projected(const Data& data, const Shape& shape, const std::vector<double>& lambda, double lambda_phi,
                        double lambda_phi_cm, double* cost, double* cost_cl = nullptr, double* cost_cm = nullptr) {
  const int order = static_cast<int>(lambda.size());
  const int np = static_cast<int>(aero::kRomPowers.size());
  const bool nl = shape.structure == RomStructure::kNonlinear;
  std::vector<Eigen::MatrixXd> phis;
  for (const ReducedRecord& r : data.train) {
    const int nlin = 3 + kLag * order;
    // Columns: u, the lags, then the powers of phi_cl and of phi_cm.
    Eigen::MatrixXd phi(r.u.size(), nlin + (nl ? 2 * np : 0));
    for (std::size_t k = 0; k < r.u.size(); ++k) phi.block<1, 3>(k, 0) = r.u[k].transpose();
    for (int i = 0; i < order; ++i) phi.middleCols(3 + kLag * i, kLag) = LagStates(lambda[i], r);
    if (nl) {
      const Eigen::VectorXd f = PhiSeries(lambda_phi, data.a, r);
      const Eigen::VectorXd fm = lambda_phi_cm == lambda_phi ? f : PhiSeries(lambda_phi_cm, data.a, r);
      for (int q = 0; q < np; ++q) {
        phi.col(nlin + q) = f.array().pow(aero::kRomPowers[q]).matrix();
        phi.col(nlin + np + q) = fm.array().pow(aero::kRomPowers[q]).matrix();
      }
    }
    phis.push_back(std::move(phi));
  }
  const Regression reg = Accumulate(phis, data.train);
  const int nlin = 3 + kLag * order;
  std::vector<int> lin_cols(nlin);
  std::iota(lin_cols.begin(), lin_cols.end(), 0);
  std::vector<int> cl_cols = lin_cols, cm_cols = lin_cols;
  for (int q = 0; nl && q < np; ++q) {
    if (shape.cl_used[q]) cl_cols.push_back(nlin + q);
    if (shape.cm_used[q]) cm_cols.push_back(nlin + np + q);
  }
  Eigen::VectorXd bcl, bcm;
  *cost = SolveSubset(reg, cl_cols, cm_cols, data.w_cl, data.w_cm, &bcl, &bcm, cost_cl, cost_cm);
  RomParameters p = shape.Blank();
  p.lambda = lambda;
  p.lambda_phi = nl ? lambda_phi : 1.0;
  p.lambda_phi_cm = nl ? lambda_phi_cm : 1.0;
  for (int j = 0; j < 3; ++j) p.d(0, j) = bcl[j], p.d(1, j) = bcm[j];
  for (int i = 0; i < order; ++i)
    for (int j = 0; j < kLag; ++j) p.c[i](0, j) = bcl[3 + kLag * i + j], p.c[i](1, j) = bcm[3 + kLag * i + j];
  for (int q = 0; nl && q < np; ++q) p.cl_poly[q] = bcl[nlin + q], p.cm_poly[q] = bcm[nlin + np + q];
  return p;
}

// Variable projection over the log-poles (and log lambda_phi), derivative-free (NLopt BOBYQA):
// the few nonlinear parameters of the model, every other one by least squares.
RomParameters ProjectedOptimum(const Data& data, const Shape& shape, const std::vector<double>& lambda0,
                               double lambda_phi0, double lambda_phi_cm0) {
  const bool nl = shape.structure == RomStructure::kNonlinear;
  const bool lcl = nl && shape.HasPhiCl(), lcm = nl && shape.HasPhiCm();
  const int n = static_cast<int>(lambda0.size()) + (lcl ? 1 : 0) + (lcm ? 1 : 0);
  std::vector<double> x;
  for (double l : lambda0) x.push_back(std::log(l));
  if (lcl) x.push_back(std::log(lambda_phi0));
  if (lcm) x.push_back(std::log(lambda_phi_cm0));
  // The separation lags of x (1.0 for an output without terms).
  auto lags_of = [lcl, lcm, m = lambda0.size()](const std::vector<double>& v) {
    std::size_t k = m;
    const double a = lcl ? std::exp(v[k++]) : 1.0;
    const double b = lcm ? std::exp(v[k++]) : 1.0;
    return std::pair{a, b};
  };
  struct Context {
    const Data* data;
    const Shape* shape;
    int order;
    std::function<std::pair<double, double>(const std::vector<double>&)> lags;
  } ctx{&data, &shape, static_cast<int>(lambda0.size()), lags_of};
  auto f = [](const std::vector<double>& v, std::vector<double>&, void* c) -> double {
    const Context& k = *static_cast<const Context*>(c);
    std::vector<double> l(k.order);
    for (int i = 0; i < k.order; ++i) l[i] = std::exp(v[i]);
    const auto [lphi, lphim] = k.lags(v);
    double cost;
    Projected(*k.data, *k.shape, l, lphi, lphim, &cost);
    return cost;
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, n);
  opt.set_lower_bounds(std::vector<double>(n, kLogLambdaMin));
  opt.set_upper_bounds(std::vector<double>(n, kLogLambdaMax));
  opt.set_min_objective(f, &ctx);
  opt.set_xtol_abs(1e-9);
  opt.set_ftol_rel(1e-13);
  opt.set_maxeval(400 * n);
  opt.set_initial_step(0.2);
  for (double& v : x) v = std::clamp(v, kLogLambdaMin + 1e-3, kLogLambdaMax - 1e-3);
  double best = 0.0;
  try {
    opt.optimize(x, best);
  } catch (const std::exception&) {
    // A failed or stopped BOBYQA leaves its best point in x: Ceres goes on from there.
  }
  std::vector<double> l(lambda0.size());
  for (std::size_t i = 0; i < l.size(); ++i) l[i] = std::exp(x[i]);
  const auto [lphi, lphim] = lags_of(x);
  double cost;
  return Projected(data, shape, l, lphi, lphim, &cost);
}

// The nonlinear start: the linear model's poles, each separation lag the best of a grid (CL's
// and CM's least squares are separate given the lags), then all by variable projection.
RomParameters NonlinearStart(const Data& data, const RomParameters& linear, const Shape& shape) {
  double best_cl = std::numeric_limits<double>::infinity(), best_cm = best_cl, lphi = 1.0, lphim = 1.0;
  for (int gi = 0; gi < 12; ++gi) {
    const double l = 0.02 * std::pow(250.0, gi / 11.0);  // 0.02 .. 5
    double cost, cl, cm;
    Projected(data, shape, linear.lambda, l, l, &cost, &cl, &cm);
    if (cl < best_cl) best_cl = cl, lphi = l;
    if (cm < best_cm) best_cm = cm, lphim = l;
  }
  return ProjectedOptimum(data, shape, linear.lambda, lphi, lphim);
}

// Mean per-record NRMSE of the whole coefficients.
void Errors(const RomParameters& p, double a, const std::vector<ReducedRecord>& recs, double* cl, double* cm) {
  *cl = *cm = 0.0;
  for (const ReducedRecord& r : recs) {
    std::vector<double> mcl, mcm;
    aero::SimulateReduced(p, a, r, &mcl, &mcm);
    std::vector<double> dcl(r.cl), dcm(r.cm);
    for (std::size_t k = 0; k < mcl.size(); ++k) {
      mcl[k] += r.cl_added[k], mcm[k] += r.cm_added[k];
      dcl[k] += r.cl_added[k], dcm[k] += r.cm_added[k];
    }
    *cl += Nrmse(mcl, dcl) / recs.size();
    *cm += Nrmse(mcm, dcm) / recs.size();
  }
}

RomCandidate Evaluate(const Data& data, const Shape& shape, const Solved& s) {
  RomCandidate c;
  c.order = shape.order;
  c.terms = shape.Terms();
  c.parameters = static_cast<int>(s.p.Pack().size());
  c.cost = s.cost;
  const double m = 2.0 * static_cast<double>(data.samples);
  c.bic = m * std::log(std::max(2.0 * s.cost, 1e-300) / m) + c.parameters * std::log(m);
  c.converged = s.converged;
  Errors(s.p, data.a, data.train, &c.train_nrmse_cl, &c.train_nrmse_cm);
  if (!data.holdout.empty()) Errors(s.p, data.a, data.holdout, &c.holdout_nrmse_cl, &c.holdout_nrmse_cm);
  return c;
}

// The chosen candidate among `cands[from..]`.
std::size_t Choose(const std::vector<RomCandidate>& cands, std::size_t from, bool holdout, const RomFitOptions& o) {
  std::size_t best = from;
  if (!holdout) {
    for (std::size_t i = from; i < cands.size(); ++i)
      if (cands[i].bic < cands[best].bic) best = i;
    return best;
  }
  auto score = [&](const RomCandidate& c) {
    return c.holdout_nrmse_cl / o.pass_nrmse_cl + c.holdout_nrmse_cm / o.pass_nrmse_cm;
  };
  for (std::size_t i = from; i < cands.size(); ++i)
    if (score(cands[i]) < score(cands[best])) best = i;
  std::size_t chosen = best;
  for (std::size_t i = from; i < cands.size(); ++i)
    // Within 2 % of the best, or within a thousandth of the pass marks (noise-free records: both
    // at round-off, where the ratio means nothing).
    if (score(cands[i]) <= 1.02 * score(cands[best]) + 1e-3 && cands[i].parameters < cands[chosen].parameters)
      chosen = i;
  return chosen;
}

std::string FileHash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return fmt::format("{:016x}", checkpoint::Checksum(s.str()));
}

// The band of reduced frequencies a record's design excited, if its manifest says.
bool BandOf(const DatasetManifest& m, double* k_lo, double* k_hi) {
  const nlohmann::json& s = m.signal;
  if (!s.is_object() || !s.contains("band") || !s["band"].is_object()) return false;
  *k_lo = s["band"].value("k_min", 0.0);
  *k_hi = s["band"].value("k_max", 0.0);
  return true;
}

aero::RomEnvelope EnvelopeOf(const std::vector<Dataset>& sets) {
  aero::RomEnvelope e;
  e.k_min = std::numeric_limits<double>::infinity();
  e.velocity_min = e.reynolds_min = std::numeric_limits<double>::infinity();
  // A record without a designed band (an imported one, a coupled run) widens the band only when
  // no record has one (then to its Nyquist frequency): a free LCO excites one k, not all to Nyquist.
  bool any_band = false;
  for (const Dataset& d : sets) {
    double lo, hi;
    any_band = any_band || BandOf(d.manifest, &lo, &hi);
  }
  for (const Dataset& d : sets) {
    const DatasetManifest& m = d.manifest;
    for (std::size_t k = 0; k < d.record.size(); ++k) {
      e.max_alpha = std::max(e.max_alpha, std::abs(d.record.alpha[k]));
      e.max_plunge = std::max(e.max_plunge, std::abs(d.record.h[k]) / m.semichord);
    }
    double k_lo = 0.0, k_hi = M_PI / (m.velocity * m.time_step / m.semichord);  // Nyquist
    if (BandOf(m, &k_lo, &k_hi) || !any_band) {
      e.k_min = std::min(e.k_min, k_lo);
      e.k_max = std::max(e.k_max, k_hi);
    }
    e.velocity_min = std::min(e.velocity_min, m.velocity);
    e.velocity_max = std::max(e.velocity_max, m.velocity);
    e.reynolds_min = std::min(e.reynolds_min, m.reynolds);
    e.reynolds_max = std::max(e.reynolds_max, m.reynolds);
  }
  return e;
}

}  // namespace

void CheckFitInput(const std::vector<Dataset>& training, const std::vector<Dataset>& holdout, const RomFitOptions& o) {
  o.Validate();
  if (training.empty()) throw InputError("rom fit", "no training records");
  std::vector<Dataset> all = training;
  all.insert(all.end(), holdout.begin(), holdout.end());
  CheckCompatible(all, o.allow_mixed_models);
  std::size_t samples = 0;
  for (const Dataset& d : training) samples += d.record.size();
  const int hi = o.order > 0 ? o.order : o.max_order;
  const int np = static_cast<int>(aero::kRomPowers.size());
  // Parameters of the largest model tried.
  const int most = (1 + 2 * kLag) * hi + 6 + (o.structure == RomStructure::kNonlinear ? 1 + 2 * np : 0);
  if (samples < static_cast<std::size_t>(20 * most)) {
    throw InputError(training.size() == 1 ? training[0].dir.string() : "the training records",
                     fmt::format("{} samples are too few for a model of order {} ({} parameters): at least "
                                 "20 per parameter ({}) are needed; give a longer record or a lower --order",
                                 samples, hi, most, 20 * most));
  }
}

RomFitSummary FitRom(const std::vector<Dataset>& training, const std::vector<Dataset>& holdout,
                     const RomFitOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  CheckFitInput(training, holdout, o);
  Data data;
  data.a = training[0].manifest.elastic_axis;
  double s_cl = 0.0, s_cm = 0.0;
  for (const Dataset& d : training) {
    data.train.push_back(Reduce(d));
    data.train_sets.push_back(&d);
    data.samples += d.record.size();
    for (std::size_t k = 0; k < d.record.size(); ++k) s_cl += d.record.cl[k] * d.record.cl[k], s_cm += d.record.cm[k] * d.record.cm[k];
  }
  for (const Dataset& d : holdout) {
    data.holdout.push_back(Reduce(d));
    data.holdout_sets.push_back(&d);
  }
  data.w_cl = s_cl > 0.0 ? 1.0 / std::sqrt(s_cl / data.samples) : 1.0;
  data.w_cm = s_cm > 0.0 ? 1.0 / std::sqrt(s_cm / data.samples) : 1.0;
  const int lo = o.order > 0 ? o.order : 1, hi = o.order > 0 ? o.order : o.max_order;
  const int np = static_cast<int>(aero::kRomPowers.size());
  RomFitSummary out;
  const bool use_holdout = !data.holdout.empty();
  out.selection = use_holdout ? "held-out records" : "BIC";
  const int linear_steps = hi - lo + 1;
  const int total_steps = linear_steps + (o.structure == RomStructure::kNonlinear ? (np + 1) * (np + 1) - 1 : 0);
  int step = 0;
  auto progress = [&](const std::string& what) {
    if (o.progress) o.progress(static_cast<double>(step) / total_steps, what);
  };
  // Candidates are compared after at most 60 iterations; the chosen one is solved to the end.
  const int candidate_iterations = std::min(o.max_iterations, 60);
  std::vector<Solved> solved;
  for (int n = lo; n <= hi; ++n) {
    progress(fmt::format("linear, order {}", n));
    Shape shape;
    shape.order = n;
    solved.push_back(Refine(data, shape, LinearStart(data, n), candidate_iterations, o.tolerance, false));
    out.candidates.push_back(Evaluate(data, shape, solved.back()));
    ++step;
  }
  std::size_t chosen = Choose(out.candidates, 0, use_holdout, o);
  Shape chosen_shape;
  chosen_shape.order = out.candidates[chosen].order;
  if (o.structure == RomStructure::kNonlinear) {
    const RomParameters linear = solved[chosen].p;
    const std::size_t first = out.candidates.size();
    std::vector<Shape> shapes;
    // Each subset of the library per output: counted in base 2 per power.
    for (int cl_mask = 0; cl_mask < (1 << np); ++cl_mask) {
      for (int cm_mask = 0; cm_mask < (1 << np); ++cm_mask) {
        if (cl_mask == 0 && cm_mask == 0) continue;
        Shape s;
        s.order = linear.order();
        s.structure = RomStructure::kNonlinear;
        for (int q = 0; q < np; ++q) {
          s.cl_used.push_back((cl_mask >> q) & 1);
          s.cm_used.push_back((cm_mask >> q) & 1);
        }
        progress("nonlinear, " + s.Terms());
        solved.push_back(Refine(data, s, NonlinearStart(data, linear, s), candidate_iterations, o.tolerance, false));
        out.candidates.push_back(Evaluate(data, s, solved.back()));
        shapes.push_back(s);
        ++step;
      }
    }
    chosen = Choose(out.candidates, first, use_holdout, o);
    chosen_shape = shapes[chosen - first];
  }
  out.candidates[chosen].chosen = true;
  // The chosen model once more, from its optimum, with the covariance.
  progress("covariance of the chosen model");
  const Solved final = Refine(data, chosen_shape, solved[chosen].p, o.max_iterations, o.tolerance, true);
  out.converged = final.converged;
  out.message = final.message;
  out.iterations = final.iterations;

  aero::RomFile& rom = out.rom;
  rom.parameters = final.p;
  rom.covariance = final.covariance;
  rom.section.semichord = training[0].manifest.semichord;
  rom.section.elastic_axis = data.a;
  rom.section.flow_model = training[0].manifest.flow_model;
  rom.envelope = EnvelopeOf(training);
  rom.lcokit_version = Version();
  rom.datasets = nlohmann::json::array();
  auto add_records = [&](const std::vector<const Dataset*>& sets, const std::vector<ReducedRecord>& recs,
                         const std::string& role) {
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const Dataset& d = *sets[i];
      rom.datasets.push_back({{"name", NameOf(d)},
                              {"dir", d.dir.string()},
                              {"role", role},
                              {"loads_csv_hash", FileHash(d.dir / "loads.csv")},
                              {"velocity_m_s", d.manifest.velocity},
                              {"flow_model", d.manifest.flow_model},
                              {"samples", d.record.size()}});
      double cl, cm;
      Errors(final.p, data.a, {recs[i]}, &cl, &cm);
      out.records.push_back({NameOf(d), d.dir.string(), role, d.manifest.velocity, cl, cm});
    }
  };
  add_records(data.train_sets, data.train, "training");
  add_records(data.holdout_sets, data.holdout, "holdout");
  nlohmann::json per_record = nlohmann::json::array();
  for (const RecordError& e : out.records)
    per_record.push_back({{"name", e.name}, {"role", e.role}, {"velocity_m_s", e.velocity},
                          {"nrmse_cl", e.nrmse_cl}, {"nrmse_cm", e.nrmse_cm}});
  rom.metrics = {{"converged", out.converged},
                 {"ceres", out.message},
                 {"iterations", out.iterations},
                 {"cost", final.cost},
                 {"selection", out.selection},
                 {"terms", chosen_shape.Terms()},
                 {"records", per_record}};
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  step = total_steps;
  progress("done");
  return out;
}

RomPrediction PredictRecord(const aero::RomFile& rom, const Dataset& d) {
  const DatasetManifest& m = d.manifest;
  const std::string where = d.dir.string();
  if (std::abs(m.elastic_axis - rom.section.elastic_axis) > 1e-9)
    throw InputError(where, fmt::format("the record's moment is about a = {}, the ROM's about a = {}",
                                        m.elastic_axis, rom.section.elastic_axis));
  if (std::abs(m.semichord - rom.section.semichord) > 1e-9 * rom.section.semichord)
    throw InputError(where, fmt::format("the record's semichord is {} m, the ROM's {} m", m.semichord,
                                        rom.section.semichord));
  const ReducedRecord r = Reduce(d);
  RomPrediction p;
  p.name = NameOf(d);
  p.dir = where;
  p.velocity = m.velocity;
  p.semichord = m.semichord;
  p.t = d.record.t;
  p.alpha = d.record.alpha;
  p.h = d.record.h;
  p.cl_data = d.record.cl;
  p.cm_data = d.record.cm;
  aero::SimulateReduced(rom.parameters, rom.section.elastic_axis, r, &p.cl_model, &p.cm_model);
  for (std::size_t k = 0; k < r.u.size(); ++k) p.cl_model[k] += r.cl_added[k], p.cm_model[k] += r.cm_added[k];
  p.nrmse_cl = Nrmse(p.cl_model, p.cl_data);
  p.nrmse_cm = Nrmse(p.cm_model, p.cm_data);
  // Worst window.
  const std::size_t n = p.t.size(), w = std::max<std::size_t>(2, n / 10), hop = std::max<std::size_t>(1, n / 20);
  auto stddev = [](const std::vector<double>& x) {
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / std::max<std::size_t>(1, x.size());
    double v = 0.0;
    for (double y : x) v += (y - mean) * (y - mean);
    return std::sqrt(v / std::max<std::size_t>(1, x.size()));
  };
  const double scl = std::max(stddev(p.cl_data), 1e-300), scm = std::max(stddev(p.cm_data), 1e-300);
  double worst = -1.0;
  for (std::size_t i0 = 0; i0 + w <= n; i0 += hop) {
    double ecl = 0.0, ecm = 0.0;
    for (std::size_t k = i0; k < i0 + w; ++k) {
      ecl += (p.cl_model[k] - p.cl_data[k]) * (p.cl_model[k] - p.cl_data[k]);
      ecm += (p.cm_model[k] - p.cm_data[k]) * (p.cm_model[k] - p.cm_data[k]);
    }
    const double ncl = std::sqrt(ecl / w) / scl, ncm = std::sqrt(ecm / w) / scm;
    if (ncl + ncm > worst) {
      worst = ncl + ncm;
      p.worst_t0 = p.t[i0];
      p.worst_t1 = p.t[i0 + w - 1];
      p.worst_nrmse_cl = ncl;
      p.worst_nrmse_cm = ncm;
    }
  }
  double amax = 0.0, hmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) amax = std::max(amax, std::abs(p.alpha[k])), hmax = std::max(hmax, std::abs(p.h[k]));
  p.envelope = rom.envelope.Outside(amax, hmax / m.semichord, 0.0, m.velocity);
  const nlohmann::json& s = m.signal;
  if (s.is_object() && s.contains("band") && s["band"].is_object()) {
    const double k_lo = s["band"].value("k_min", 0.0), k_hi = s["band"].value("k_max", 0.0);
    const std::string band = rom.envelope.Outside(0.0, 0.0, k_lo, 0.0) + rom.envelope.Outside(0.0, 0.0, k_hi, 0.0);
    if (!band.empty()) p.envelope += (p.envelope.empty() ? "" : "; ") + band;
  }
  return p;
}

}  // namespace lcokit::rom

namespace lcokit::rom {

std::vector<MeasuredResponse> MeasuredFrequencyResponse(const Dataset& d, bool* pitch) {
  const nlohmann::json& s = d.manifest.signal;
  std::vector<MeasuredResponse> out;
  if (!s.is_object() || s.value("type", "") != "multisine") return out;
  const std::string dof = s.value("dof", "");
  if (dof != "pitch" && dof != "plunge") return out;
  *pitch = dof == "pitch";
  const nlohmann::json& ch = s[dof];
  if (!ch.is_object() || !ch.contains("frequencies_hz") || !ch.contains("period_s")) return out;
  const double period = ch["period_s"].get<double>();
  const DatasetRecord& r = d.record;
  const double dt = d.manifest.time_step;
  const std::size_t n = static_cast<std::size_t>(std::llround(period / dt));
  if (n < 8 || n > r.size()) return out;
  const std::size_t first = r.size() - n;
  const double b = d.manifest.semichord;
  for (double f : ch["frequencies_hz"]) {
    const double w = 2.0 * M_PI * f;
    std::complex<double> x(0.0), cl(0.0), cm(0.0);
    for (std::size_t k = first; k < r.size(); ++k) {
      const std::complex<double> e = std::exp(std::complex<double>(0.0, -w * r.t[k]));
      x += e * (*pitch ? r.alpha[k] : r.h[k] / b);
      cl += e * r.cl[k];
      cm += e * r.cm[k];
    }
    out.push_back({w * b / d.manifest.velocity, cl / x, cm / x});
  }
  return out;
}

}  // namespace lcokit::rom
