#include "lcokit/cfd/solver.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "lcokit/core/error.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace lcokit::cfd {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool Finite(const Eigen::Vector3d& w) { return w.allFinite(); }

// 2-D cross product.
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

std::string ToString(SteadySummary::Status status) {
  switch (status) {
    case SteadySummary::Status::kConverged:
      return "converged";
    case SteadySummary::Status::kNoConvergence:
      return "not converged";
    case SteadySummary::Status::kDiverged:
      return "diverged";
  }
  return "unknown";
}

void SolverOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& accepted) {
    throw InputError("cfd." + field, fmt::format("{} is not accepted: {}", value, accepted));
  };
  if (!(beta > 0.0) || !std::isfinite(beta)) fail("beta", beta, "must be a positive number");
  if (!(muscl.kappa >= -1.0 && muscl.kappa <= 1.0))
    fail("kappa", muscl.kappa, "must be in [-1, 1]");
  if (!(cfl_start > 0.0) || !std::isfinite(cfl_start))
    fail("cfl_start", cfl_start, "must be positive");
  if (!(cfl_max >= cfl_start) || !std::isfinite(cfl_max))
    fail("cfl", cfl_max, "must be finite and at least cfl_start");
  if (cfl_ramp_iterations < 1) fail("cfl_ramp_iterations", cfl_ramp_iterations, "must be >= 1");
  if (!(turbulence_cfl_factor > 0.0))
    fail("turbulence_cfl_factor", turbulence_cfl_factor, "must be positive");
  if (linear_sweeps < 1 || linear_sweeps > 50)
    fail("linear_sweeps", linear_sweeps, "must be 1..50");
  if (max_iterations < 1) fail("max_iterations", max_iterations, "must be >= 1");
  if (!(residual_drop > 0.0 && residual_drop < 1.0))
    fail("residual_drop", residual_drop, "must be in (0, 1)");
  if (!(load_tolerance > 0.0)) fail("load_tolerance", load_tolerance, "must be positive");
  if (load_window < 1) fail("load_window", load_window, "must be >= 1");
  if (!(divergence_factor > 1.0)) fail("divergence_factor", divergence_factor, "must be > 1");
  if (threads < 1 || threads > 2) fail("threads", threads, "must be 1 or 2");
}

FlowSolver::FlowSolver(const StructuredGrid& grid, double chord, const FlowConditions& conditions,
                       const SolverOptions& options)
    : grid_(grid), conditions_(conditions), options_(options), ni_(grid.ni()), nj_(grid.nj()),
      grid_n_(grid) {
  options_.Validate();
  // Small grids on one thread: below ~5000 cells the fork-join of the parallel loops costs more
  // than the work, and spinning waits hurt badly on a busy machine.
  if (ni_ * nj_ < 5000) options_.threads = 1;
#ifdef _OPENMP
  // OMP_NUM_THREADS (or omp_set_num_threads) is a cap: the loops' num_threads clauses would
  // override it. Until 2026-12-21 they did: runs "on one thread" used two.
  options_.threads = std::min(options_.threads, std::max(1, omp_get_max_threads()));
#endif
  LCOKIT_CHECK_MSG(chord > 0.0, "chord must be positive");
  if (!(conditions.reynolds > 0.0) || !std::isfinite(conditions.reynolds))
    throw InputError("flow.reynolds",
                     fmt::format("{} is not a positive number", conditions.reynolds));
  if (!std::isfinite(conditions.alpha_deg) || std::abs(conditions.alpha_deg) > 90.0)
    throw InputError("alpha", fmt::format("{} deg is outside [-90, 90]", conditions.alpha_deg));
  for (int j = 0; j <= nj_; ++j)
    for (int i = 0; i <= ni_; ++i) {
      grid_.x(i, j) /= chord;
      grid_.y(i, j) /= chord;
    }
  const double a = conditions.alpha_deg * kPi / 180.0;
  u_inf_ = {std::cos(a), std::sin(a)};
  nu_ = viscous() ? 1.0 / conditions.reynolds : 0.0;
  BuildGeometry();
  BuildNodeStencils();
  BuildLineUnits();
  InitialiseFreeStream();
}

void FlowSolver::UpdateMetrics() {
  // Everything that depends on the node positions (called again when the grid moves).
  const int np = (ni_ + 4) * (nj_ + 4);
  centre_.assign(np, Eigen::Vector2d::Zero());
  volume_.assign(np, 0.0);
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      centre_[P(i, j)] = grid_.CellCentre(i, j);
      volume_[P(i, j)] = grid_.CellArea(i, j);
      if (!(volume_[P(i, j)] > 0.0)) {
        const Eigen::Vector2d x = centre_[P(i, j)];
        throw InputError("cfd grid",
                         fmt::format("cell ({}, {}) at x/c = {:.4f}, y/c = {:.4f} has area "
                                     "{:.3g}: the grid is folded there (a coarser wall "
                                     "spacing or motion than the grid can take)",
                                     i, j, x.x(), x.y(), volume_[P(i, j)]));
      }
    }
  // Ghost centres: across the wake cut the partner cells; elsewhere mirrored through the face.
  for (int i = 0; i < ni_; ++i) {
    const Eigen::Vector2d mid = 0.5 * (grid_.node(i, 0) + grid_.node(i + 1, 0));
    for (int g = 1; g <= 2; ++g) {
      centre_[P(i, -g)] = grid_.IsWakeCutFace(i)
                              ? centre_[P(grid_.WakeCellPartner(i), g - 1)]
                              : Eigen::Vector2d(2.0 * mid - centre_[P(i, g - 1)]);
      const Eigen::Vector2d top = 0.5 * (grid_.node(i, nj_) + grid_.node(i + 1, nj_));
      centre_[P(i, nj_ - 1 + g)] = 2.0 * top - centre_[P(i, nj_ - g)];
    }
  }
  for (int j = 0; j < nj_; ++j)
    for (int g = 1; g <= 2; ++g) {
      const Eigen::Vector2d left = 0.5 * (grid_.node(0, j) + grid_.node(0, j + 1));
      const Eigen::Vector2d right = 0.5 * (grid_.node(ni_, j) + grid_.node(ni_, j + 1));
      centre_[P(-g, j)] = 2.0 * left - centre_[P(g - 1, j)];
      centre_[P(ni_ - 1 + g, j)] = 2.0 * right - centre_[P(ni_ - g, j)];
    }

  normal_i_.resize((ni_ + 1) * nj_);
  length_i_.resize((ni_ + 1) * nj_);
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i <= ni_; ++i) {
      const Eigen::Vector2d s = grid_.IFaceNormal(i, j);
      length_i_[i + (ni_ + 1) * j] = s.norm();
      normal_i_[i + (ni_ + 1) * j] = s / s.norm();
    }
  normal_j_.resize(ni_ * (nj_ + 1));
  length_j_.resize(ni_ * (nj_ + 1));
  for (int j = 0; j <= nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      const Eigen::Vector2d s = grid_.JFaceNormal(i, j);
      length_j_[i + ni_ * j] = s.norm();
      normal_j_[i + ni_ * j] = s / s.norm();
    }

  // Diamond weights of the interior faces; at the wall, the half-diamond from the face midpoint.
  diamond_i_.resize((ni_ + 1) * nj_);
  for (int j = 0; j < nj_; ++j)
    for (int i = 1; i < ni_; ++i)
      diamond_i_[i + (ni_ + 1) * j] = DiamondGradientWeights(
          centre_[P(i - 1, j)], centre_[P(i, j)], grid_.node(i, j), grid_.node(i, j + 1));
  diamond_j_.resize(ni_ * (nj_ + 1));
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      Eigen::Vector2d left = centre_[P(i, j - 1)];
      if (j == 0 && IsWall(i)) left = 0.5 * (grid_.node(i, 0) + grid_.node(i + 1, 0));
      diamond_j_[i + ni_ * j] =
          DiamondGradientWeights(left, centre_[P(i, j)], grid_.node(i, j), grid_.node(i + 1, j));
    }
}

void FlowSolver::BuildGeometry() {
  const int np = (ni_ + 4) * (nj_ + 4);
  vg_i_.assign((ni_ + 1) * nj_, 0.0);
  vg_j_.assign(ni_ * (nj_ + 1), 0.0);
  wall_velocity_.assign(ni_, Eigen::Vector2d::Zero());
  UpdateMetrics();
  wall_distance_ = WallDistance(grid_);
  // Nearest wall face of each cell (for the friction velocity of low-Reynolds-number models).
  nearest_wall_.assign(ni_ * nj_, 0);
  wall_friction_velocity_.assign(ni_, 0.0);
  if (options_.model == TurbulenceModel::kKEpsilon) {
    const int tel = grid_.trailing_edge_lower(), teu = grid_.trailing_edge_upper();
    for (int j = 0; j < nj_; ++j)
      for (int i = 0; i < ni_; ++i) {
        const Eigen::Vector2d x = centre_[P(i, j)];
        double best = std::numeric_limits<double>::infinity();
        for (int f = tel; f < teu; ++f) {
          const Eigen::Vector2d a = grid_.node(f, 0), b = grid_.node(f + 1, 0);
          const Eigen::Vector2d ab = b - a;
          const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
          const double d = (a + t * ab - x).squaredNorm();
          if (d < best) {
            best = d;
            nearest_wall_[i + ni_ * j] = f;
          }
        }
      }
  }

  const int nf_i = (ni_ + 1) * nj_, nf_j = ni_ * (nj_ + 1);
  jac_i_.assign(nf_i, FaceJacobian{});
  jac_j_.assign(nf_j, FaceJacobian{});
  for (auto* m : {&diag_, &west_, &east_, &south_, &north_}) m->assign(np, Eigen::Matrix3d::Zero());
  w_.assign(np, Eigen::Vector3d::Zero());
  dw_.assign(np, Eigen::Vector3d::Zero());
  res_.assign(np, Eigen::Vector3d::Zero());
  t_.assign(np, TurbulenceState{});
  nu_t_.assign(np, 0.0);
  dtau_.assign(np, 0.0);
  grad_u_.assign(np, Eigen::Matrix2d::Zero());
  grad_t_.assign(np,
                 std::array<Eigen::Vector2d, 2>{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()});
}

void FlowSolver::BuildNodeStencils() {
  nodes_.assign((ni_ + 1) * (nj_ + 1), NodeStencil{});
  const int tel = grid_.trailing_edge_lower(), teu = grid_.trailing_edge_upper();
  for (int j = 0; j <= nj_; ++j)
    for (int i = 0; i <= ni_; ++i) {
      NodeStencil& s = nodes_[i + (ni_ + 1) * j];
      if (j == 0 && i >= tel && i <= teu) {
        s.wall = true;
        continue;
      }
      std::vector<int> cells;
      if (i == 0 || i == ni_ || j == nj_) {
        // Outer boundary nodes: the mean of the adjacent interior cells.
        const int ic = std::clamp(i == ni_ ? ni_ - 1 : i, 0, ni_ - 1);
        const int jc = std::clamp(j == nj_ ? nj_ - 1 : j, 0, nj_ - 1);
        cells.push_back(P(ic, jc));
        if (i == 0 || i == ni_) {
          if (j > 0 && j < nj_) cells.push_back(P(ic, j - 1));
          if (j == 0) cells.push_back(P(ic, -1));  // Across the cut at the outflow corner.
        } else if (i > 0) {
          cells.push_back(P(i - 1, jc));
        }
        s.count = static_cast<int>(cells.size());
        for (int k = 0; k < s.count; ++k) {
          s.cell[k] = cells[k];
          s.weight[k] = 1.0 / s.count;
        }
        continue;
      }
      // Interior and wake-cut nodes: the four surrounding cells (ghosts across the cut).
      cells = {P(i - 1, j - 1), P(i, j - 1), P(i - 1, j), P(i, j)};
      const Eigen::Vector2d x0 = grid_.node(i, j);
      Eigen::Vector2d r = Eigen::Vector2d::Zero();
      Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
      for (int c : cells) {
        const Eigen::Vector2d d = centre_[c] - x0;
        r += d;
        m += d * d.transpose();
      }
      Eigen::Vector2d lambda = Eigen::Vector2d::Zero();
      if (std::abs(m.determinant()) > 1e-14 * m.squaredNorm()) lambda = -m.inverse() * r;
      double sum = 0.0;
      s.count = 4;
      for (int k = 0; k < 4; ++k) {
        s.cell[k] = cells[k];
        s.weight[k] = std::clamp(1.0 + lambda.dot(centre_[cells[k]] - x0), 0.0, 2.0);
        sum += s.weight[k];
      }
      for (int k = 0; k < 4; ++k) s.weight[k] /= sum;
    }
}

Eigen::Vector3d FlowSolver::FarFieldState(const Eigen::Vector2d& x) const {
  const Eigen::Vector2d d = x - Eigen::Vector2d(0.25, 0.0);
  const double r2 = std::max(d.squaredNorm(), 1e-12);
  const Eigen::Vector2d u =
      u_inf_ + circulation_ / (2.0 * kPi * r2) * Eigen::Vector2d(d.y(), -d.x());
  return {0.5 * (1.0 - u.squaredNorm()), u.x(), u.y()};
}

void FlowSolver::InitialiseFreeStream() {
  circulation_ = 0.0;
  const Eigen::Vector3d w(0.0, u_inf_.x(), u_inf_.y());
  const TurbulenceState t = FreeStreamValues(options_.model, nu_);
  std::fill(w_.begin(), w_.end(), w);
  std::fill(t_.begin(), t_.end(), t);
  std::fill(dw_.begin(), dw_.end(), Eigen::Vector3d::Zero());
  FillGhosts();
  UpdateEddyViscosity();
}

void FlowSolver::CopyStateFrom(const FlowSolver& other) {
  LCOKIT_CHECK_MSG(other.ni_ == ni_ && other.nj_ == nj_, "CopyStateFrom: different grids");
  w_ = other.w_;
  t_ = other.t_;
  circulation_ = other.circulation_;
  inherited_reference_ = other.steady_reference_;
  for (int e = 0; e < 3; ++e)
    inherited_reference_[e] = std::max(inherited_reference_[e], other.inherited_reference_[e]);
  FillGhosts();
  UpdateEddyViscosity();
}

void FlowSolver::FillGhosts() {
  const TurbulenceState t_inf = FreeStreamValues(options_.model, nu_);
  const int nt = TurbulenceVariableCount(options_.model);
  // j = 0 row: wake cut partners or the wall.
  for (int i = 0; i < ni_; ++i) {
    if (grid_.IsWakeCutFace(i)) {
      const int pi = grid_.WakeCellPartner(i);
      for (int g = 1; g <= 2; ++g) {
        w_[P(i, -g)] = w_[P(pi, g - 1)];
        t_[P(i, -g)] = t_[P(pi, g - 1)];
      }
      continue;
    }
    const Eigen::Vector2d uw = wall_velocity_[i];
    const Eigen::Vector2d n = normal_j_[i];
    const double d1 = wall_distance_(i, 0);
    const TurbulenceState tw = WallValues(options_.model, nu_, d1);
    // Pressure (and the slip wall's tangential velocity) extrapolated linearly from the first
    // two cells, so that the wall cell is not made an extremum for the limiter; velocity
    // reflected through the wall value (no-slip) or its normal component reflected (slip).
    const Eigen::Vector3d& w0 = w_[P(i, 0)];
    const Eigen::Vector3d& w1 = w_[P(i, 1)];
    for (int g = 1; g <= 2; ++g) {
      const Eigen::Vector3d& in = w_[P(i, g - 1)];
      const Eigen::Vector3d lin = (1.0 + g) * w0 - g * w1;  // Linear extrapolation to cell -g.
      const Eigen::Vector2d u = in.tail<2>();
      Eigen::Vector2d ug;
      if (viscous()) {
        ug = 2.0 * uw - u;
      } else {
        const Eigen::Vector2d ul = lin.tail<2>();
        ug = ul - (ul - uw).dot(n) * n - (u - uw).dot(n) * n;
      }
      w_[P(i, -g)] = Eigen::Vector3d(lin[0], ug.x(), ug.y());
      for (int k = 0; k < nt; ++k) t_[P(i, -g)][k] = 2.0 * tw[k] - t_[P(i, g - 1)][k];
    }
  }
  // Far field: the C and the outflow lines.
  for (int i = 0; i < ni_; ++i) {
    const Eigen::Vector3d wf = FarFieldState(0.5 * (grid_.node(i, nj_) + grid_.node(i + 1, nj_)));
    for (int g = 0; g < 2; ++g) {
      w_[P(i, nj_ + g)] = wf;
      t_[P(i, nj_ + g)] = t_inf;
    }
  }
  for (int j = 0; j < nj_; ++j) {
    const Eigen::Vector3d wl = FarFieldState(0.5 * (grid_.node(0, j) + grid_.node(0, j + 1)));
    const Eigen::Vector3d wr = FarFieldState(0.5 * (grid_.node(ni_, j) + grid_.node(ni_, j + 1)));
    for (int g = 1; g <= 2; ++g) {
      w_[P(-g, j)] = wl;
      w_[P(ni_ - 1 + g, j)] = wr;
      t_[P(-g, j)] = t_inf;
      t_[P(ni_ - 1 + g, j)] = t_inf;
    }
  }
}

Eigen::Vector3d FlowSolver::NodeState(int i, int j) const {
  const NodeStencil& s = nodes_[i + (ni_ + 1) * j];
  if (s.wall) {
    const Eigen::Vector2d& uw = wall_velocity_[std::min(i, grid_.trailing_edge_upper() - 1)];
    return {0.0, uw.x(), uw.y()};
  }
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  for (int k = 0; k < s.count; ++k) q += s.weight[k] * w_[s.cell[k]];
  return q;
}

double FlowSolver::NodeTurbulence(int i, int j, int k) const {
  const NodeStencil& s = nodes_[i + (ni_ + 1) * j];
  if (s.wall) {
    const int iw = std::clamp(i, grid_.trailing_edge_lower(), grid_.trailing_edge_upper() - 1);
    return WallValues(options_.model, nu_, wall_distance_(iw, 0))[k];
  }
  double q = 0.0;
  for (int c = 0; c < s.count; ++c) q += s.weight[c] * t_[s.cell[c]][k];
  return q;
}

void FlowSolver::UpdateEddyViscosity() {
  if (TurbulenceVariableCount(options_.model) == 0) return;
  ComputeCellGradients();
  const int np = static_cast<int>(nu_t_.size());
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int c = 0; c < np; ++c) nu_t_[c] = 0.0;
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      TurbulencePoint pt;
      const int c = P(i, j);
      pt.t = t_[c];
      pt.grad_t = grad_t_[c];
      pt.grad_u = grad_u_[c];
      pt.nu = nu_;
      pt.wall_distance = wall_distance_(i, j);
      pt.friction_velocity = wall_friction_velocity_[nearest_wall_[i + ni_ * j]];
      nu_t_[c] = EddyViscosity(options_.model, pt);
    }
  // Ghosts: across the cut the partner's, at the wall mirrored (zero on the face), far field
  // the free stream's.
  TurbulencePoint inf;
  inf.t = FreeStreamValues(options_.model, nu_);
  inf.nu = nu_;
  inf.wall_distance = 1e3;
  const double nu_t_inf = EddyViscosity(options_.model, inf);
  for (int i = 0; i < ni_; ++i) {
    for (int g = 1; g <= 2; ++g) {
      nu_t_[P(i, -g)] =
          grid_.IsWakeCutFace(i) ? nu_t_[P(grid_.WakeCellPartner(i), g - 1)] : -nu_t_[P(i, g - 1)];
      nu_t_[P(i, nj_ - 1 + g)] = nu_t_inf;
    }
  }
  for (int j = 0; j < nj_; ++j)
    for (int g = 1; g <= 2; ++g) nu_t_[P(-g, j)] = nu_t_[P(ni_ - 1 + g, j)] = nu_t_inf;
}

double FlowSolver::FaceNuEff(int l, int r) const {
  return nu_ + std::max(0.0, 0.5 * (nu_t_[l] + nu_t_[r]));
}

void FlowSolver::ComputeCellGradients() {
  // Green-Gauss with face values the mean of the two cells (ghosts included: at the wall the
  // mirrored ghost makes the face value the wall value).
  const int nt = TurbulenceVariableCount(options_.model);
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      const int c = P(i, j);
      Eigen::Matrix2d gu = Eigen::Matrix2d::Zero();
      std::array<Eigen::Vector2d, 2> gt{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
      auto add = [&](int nb, const Eigen::Vector2d& s) {
        const Eigen::Vector2d uf = 0.5 * (w_[c].tail<2>() + w_[nb].tail<2>());
        gu += uf * s.transpose();
        for (int k = 0; k < nt; ++k) gt[k] += 0.5 * (t_[c][k] + t_[nb][k]) * s;
      };
      add(P(i + 1, j), normal_i_[i + 1 + (ni_ + 1) * j] * length_i_[i + 1 + (ni_ + 1) * j]);
      add(P(i - 1, j), -normal_i_[i + (ni_ + 1) * j] * length_i_[i + (ni_ + 1) * j]);
      add(P(i, j + 1), normal_j_[i + ni_ * (j + 1)] * length_j_[i + ni_ * (j + 1)]);
      add(P(i, j - 1), -normal_j_[i + ni_ * j] * length_j_[i + ni_ * j]);
      const double v = volume_[c];
      grad_u_[c] = gu / v;
      for (int k = 0; k < nt; ++k) grad_t_[c][k] = gt[k] / v;
    }
}

Eigen::Vector3d FlowSolver::FaceFlux(int ll, int l, int r, int rr, const Eigen::Vector2d& n,
                                     double len, double vg, const DiamondWeights* diamond,
                                     const Eigen::Vector3d& node_a, const Eigen::Vector3d& node_b,
                                     Eigen::Matrix3d* dl, Eigen::Matrix3d* dr) const {
  // Inviscid: MUSCL states along the grid line (first order at the far field, ll < 0), Roe.
  Eigen::Vector3d wl = w_[l], wr = w_[r];
  if (ll >= 0) MusclFaceStates(w_[ll], w_[l], w_[r], w_[rr], options_.muscl, &wl, &wr);
  Eigen::Vector3d flux = AcRoeFlux(wl, wr, n, vg, options_.beta, dl, dr) * len;
  *dl *= len;
  *dr *= len;
  if (diamond != nullptr) {  // Viscous: full stress on the diamond gradient.
    Eigen::Matrix2d g;
    for (int c = 0; c < 2; ++c)
      g.row(c) = FaceGradient(*diamond, w_[l][c + 1], w_[r][c + 1], node_a[c + 1], node_b[c + 1])
                     .transpose();
    const double nu_eff = FaceNuEff(l, r);
    flux -= ViscousFlux(g, n, nu_eff) * len;
    *dl -= ViscousFluxJacobian(diamond->left, n, nu_eff) * len;
    *dr -= ViscousFluxJacobian(diamond->right, n, nu_eff) * len;
  }
  return flux;
}

Eigen::Vector3d FlowSolver::WallViscousFlux(int i) const {
  // The half-diamond from the face midpoint (the wall velocity) to the first cell centre.
  if (!viscous()) return Eigen::Vector3d::Zero();
  Eigen::Matrix2d g;
  for (int c = 0; c < 2; ++c)
    g.row(c) = (diamond_j_[i].right * (w_[P(i, 0)][c + 1] - wall_velocity_[i][c])).transpose();
  return ViscousFlux(g, normal_j_[i], nu_);
}

void FlowSolver::AssembleMeanFlow(bool jacobian) {
  const double beta = options_.beta;
  const bool visc = viscous();
  std::vector<Eigen::Vector3d> flux_i((ni_ + 1) * nj_), flux_j(ni_ * (nj_ + 1));

  // i-faces.
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i <= ni_; ++i) {
      Eigen::Matrix3d dl, dr;
      const int f = i + (ni_ + 1) * j;
      const bool boundary = i == 0 || i == ni_;
      const bool viscous_face = visc && !boundary;
      flux_i[f] =
          FaceFlux(boundary ? -1 : P(i - 2, j), P(i - 1, j), P(i, j), P(i + 1, j), normal_i_[f],
                   length_i_[f], vg_i_[f], viscous_face ? &diamond_i_[f] : nullptr,
                   viscous_face ? NodeState(i, j) : Eigen::Vector3d::Zero(),
                   viscous_face ? NodeState(i, j + 1) : Eigen::Vector3d::Zero(), &dl, &dr);
      if (jacobian) jac_i_[f] = {dl, dr};
    }

    // j-faces.
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j <= nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      Eigen::Matrix3d dl, dr;
      const int f = i + ni_ * j;
      const Eigen::Vector2d& n = normal_j_[f];
      const double len = length_j_[f];
      if (j == 0 && IsWall(i)) {
        // Wall: pressure of the first cell, no convective momentum flux, the wall shear.
        const int r = P(i, 0);
        const double p0 = w_[r][0];
        Eigen::Vector3d fw(beta * wall_velocity_[i].dot(n), p0 * n.x(), p0 * n.y());
        fw = (fw - WallViscousFlux(i)) * len;
        dl.setZero();
        dr.setZero();
        dr(1, 0) = n.x() * len;
        dr(2, 0) = n.y() * len;
        if (visc) dr -= ViscousFluxJacobian(diamond_j_[f].right, n, nu_) * len;
        flux_j[f] = fw;
        if (jacobian) jac_j_[f] = {dl, dr};
        continue;
      }
      const bool boundary = j == nj_;
      const bool viscous_face = visc && !boundary;
      flux_j[f] = FaceFlux(boundary ? -1 : P(i, j - 2), P(i, j - 1), P(i, j), P(i, j + 1), n, len,
                           vg_j_[f], viscous_face ? &diamond_j_[f] : nullptr,
                           viscous_face ? NodeState(i, j) : Eigen::Vector3d::Zero(),
                           viscous_face ? NodeState(i + 1, j) : Eigen::Vector3d::Zero(), &dl, &dr);
      if (jacobian) jac_j_[f] = {dl, dr};
    }

    // Gather: R = sum of the fluxes out of the cell.
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i)
      res_[P(i, j)] = flux_i[i + 1 + (ni_ + 1) * j] - flux_i[i + (ni_ + 1) * j] +
                      flux_j[i + ni_ * (j + 1)] - flux_j[i + ni_ * j];
}

void FlowSolver::ComputeTimeSteps(double cfl) {
  const double beta = options_.beta;
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      const int c = P(i, j);
      const double v = volume_[c];
      double rho = 0.0;
      auto face = [&](const Eigen::Vector2d& n, double len, double vg, int nb) {
        const Eigen::Vector2d u = 0.5 * (w_[c].tail<2>() + w_[nb].tail<2>());
        const double theta_p = u.dot(n) - 0.5 * vg;
        const double nu_eff = viscous() ? FaceNuEff(c, nb) : 0.0;
        rho += (std::abs(theta_p) + std::sqrt(theta_p * theta_p + beta)) * len +
               2.0 * nu_eff * len * len / v;
      };
      face(normal_i_[i + 1 + (ni_ + 1) * j], length_i_[i + 1 + (ni_ + 1) * j],
           vg_i_[i + 1 + (ni_ + 1) * j], P(i + 1, j));
      face(normal_i_[i + (ni_ + 1) * j], length_i_[i + (ni_ + 1) * j], vg_i_[i + (ni_ + 1) * j],
           P(i - 1, j));
      face(normal_j_[i + ni_ * (j + 1)], length_j_[i + ni_ * (j + 1)], vg_j_[i + ni_ * (j + 1)],
           P(i, j + 1));
      face(normal_j_[i + ni_ * j], length_j_[i + ni_ * j], vg_j_[i + ni_ * j], P(i, j - 1));
      dtau_[c] = cfl * v / (0.5 * rho);
    }
}

void FlowSolver::SolveMeanFlowLines() {
  // Implicit operator per cell from the face Jacobians.
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      const int c = P(i, j);
      const FaceJacobian& e = jac_i_[i + 1 + (ni_ + 1) * j];
      const FaceJacobian& w = jac_i_[i + (ni_ + 1) * j];
      const FaceJacobian& n = jac_j_[i + ni_ * (j + 1)];
      const FaceJacobian& s = jac_j_[i + ni_ * j];
      diag_[c] = (volume_[c] / dtau_[c]) * Eigen::Matrix3d::Identity() + e.left - w.right + n.left -
                 s.right;
      if (unsteady_) diag_[c].diagonal().tail<2>().array() += TimeCoefficient() * volume_[c];
      east_[c] = i + 1 < ni_ ? e.right : Eigen::Matrix3d::Zero();
      west_[c] = i > 0 ? Eigen::Matrix3d(-w.left) : Eigen::Matrix3d::Zero();
      north_[c] = j + 1 < nj_ ? n.right : Eigen::Matrix3d::Zero();
      south_[c] =
          (j > 0 || grid_.IsWakeCutFace(i)) ? Eigen::Matrix3d(-s.left) : Eigen::Matrix3d::Zero();
    }

  // Block-tridiagonal LU of each line unit, once per iteration: with the unit's cells
  // c_0 .. c_{n-1}, sub_k / sup_k the blocks coupling c_k to c_{k-1} / c_{k+1},
  //   m_inv_k = (D_k - sub_k C_{k-1})^-1,  C_k = m_inv_k sup_k.
  const int units = static_cast<int>(units_.size());
  std::vector<std::vector<Eigen::Matrix3d>> m_inv(units), c_up(units);
#pragma omp parallel for num_threads(options_.threads) schedule(dynamic, 4)
  for (int u = 0; u < units; ++u) {
    const LineUnit& line = units_[u];
    const int n = static_cast<int>(line.cells.size());
    m_inv[u].resize(n);
    c_up[u].resize(n);
    for (int k = 0; k < n; ++k) {
      const LineCell& lc = line.cells[k];
      Eigen::Matrix3d m = diag_[lc.c];
      if (k > 0) m -= (lc.down ? north_[lc.c] : south_[lc.c]) * c_up[u][k - 1];
      m_inv[u][k] = m.inverse();
      c_up[u][k] = m_inv[u][k] * (lc.down ? south_[lc.c] : north_[lc.c]);
    }
  }

  std::vector<Eigen::Vector3d> snapshot;
  std::fill(dw_.begin(), dw_.end(), Eigen::Vector3d::Zero());
  auto solve_unit = [&](int u, int part, std::vector<Eigen::Vector3d>& rhs) {
    const LineUnit& line = units_[u];
    const int n = static_cast<int>(line.cells.size());
    auto value = [&](int ii, int jj) -> const Eigen::Vector3d& {
      return column_part_[ii] == part ? dw_[P(ii, jj)] : snapshot[P(ii, jj)];
    };
    rhs.resize(n);
    for (int k = 0; k < n; ++k) {
      const LineCell& lc = line.cells[k];
      Eigen::Vector3d b = -res_[lc.c];
      if (lc.i > 0) b -= west_[lc.c] * value(lc.i - 1, lc.j);
      if (lc.i + 1 < ni_) b -= east_[lc.c] * value(lc.i + 1, lc.j);
      if (k > 0) b -= (lc.down ? north_[lc.c] : south_[lc.c]) * rhs[k - 1];
      rhs[k] = m_inv[u][k] * b;
    }
    for (int k = n - 2; k >= 0; --k) rhs[k] -= c_up[u][k] * rhs[k + 1];
    for (int k = 0; k < n; ++k) dw_[line.cells[k].c] = rhs[k];
  };
  for (int sweep = 0; sweep < options_.linear_sweeps; ++sweep) {
    snapshot = dw_;
#pragma omp parallel num_threads(options_.threads)
    {
      std::vector<Eigen::Vector3d> rhs;
#pragma omp for schedule(static, 1)
      for (int part = 0; part < 2; ++part) {
        const std::vector<int>& order = part_units_[part];
        for (int u : order) solve_unit(u, part, rhs);
        for (auto it = order.rbegin(); it != order.rend(); ++it) solve_unit(*it, part, rhs);
      }
    }
  }
}

void FlowSolver::BuildLineUnits(bool trailing_edges_together) {
  // Lines along j; in the wake the two columns facing each other across the cut form one line
  // from the far field below, through the cut, to the far field above (the cut's coupling is the
  // strongest there: cells 1e-4 high and O(1) long).
  //
  // The two halves of the C see each other's latest values only between sweeps (a Jacobi
  // coupling). By default they are the wake with the lower surface up to about mid-chord, and
  // the rest: they meet in the middle of the lower surface and at the upper trailing edge, where
  // the last airfoil column and the first upper wake column (cells ~2.5e-4 c wide and 2e-3 c
  // high on the seed grid: their i-faces carry the strongest coupling there) are then coupled
  // by Jacobi only. With `trailing_edges_together` the halves are instead the middle of the
  // airfoil round the leading edge (i in [ni/2 - ni/4, ni/2 + ni/4)) and the rest (both
  // trailing edges and the wake), so that they meet on the attached parts of both surfaces.
  // Used for k-eps in dual time (StartUnsteady): on the 220 x 22 test grid with 200 airfoil
  // cells, with the lagged u_tau, 0 instead of 7 of 20 forced-pitch steps at the inner cap
  // (studies/cfd-validation/ke-unsteady.md, 2026-12-14). Not the default: it made the steady
  // k-eps start on the seed grid worse (not converged in 3000 iterations, residual drop 2.4e-6,
  // against converged in 1715), and it would change every other model's results.
  units_.clear();
  const int wake = grid_.wake_cells();
  column_part_.assign(ni_, 0);
  const int split = std::max(wake, ni_ / 2 - wake);  // Balances the cell counts of the halves.
  part_units_[0].clear();
  part_units_[1].clear();
  for (int i = 0; i < ni_ - wake; ++i) {
    LineUnit line;
    if (i < wake) {
      const int p = grid_.WakeCellPartner(i);
      for (int j = nj_ - 1; j >= 0; --j) line.cells.push_back({P(p, j), p, j, true});
    }
    for (int j = 0; j < nj_; ++j) line.cells.push_back({P(i, j), i, j, false});
    const int part = i < split ? 0 : 1;
    column_part_[i] = part;
    if (i < wake) column_part_[grid_.WakeCellPartner(i)] = part;
    part_units_[part].push_back(static_cast<int>(units_.size()));
    units_.push_back(std::move(line));
  }
  const int lo = ni_ / 2 - ni_ / 4, hi = ni_ / 2 + ni_ / 4;
  if (!trailing_edges_together || wake >= lo) return;
  // Unit i (i < ni - wake) is column i, with its partner column for i < wake. Part 0 in sweep
  // order: the upper surface towards the TE, the wake from the TE out, the lower surface from
  // the TE; part 1 round the leading edge.
  part_units_[0].clear();
  part_units_[1].clear();
  for (int i = hi; i < ni_ - wake; ++i) part_units_[0].push_back(i);
  for (int i = wake - 1; i >= 0; --i) part_units_[0].push_back(i);
  for (int i = wake; i < lo; ++i) part_units_[0].push_back(i);
  for (int i = lo; i < hi; ++i) part_units_[1].push_back(i);
  for (int i = 0; i < ni_ - wake; ++i) {
    const int part = i >= lo && i < hi ? 1 : 0;
    column_part_[i] = part;
    if (i < wake) column_part_[grid_.WakeCellPartner(i)] = part;
  }
}

void FlowSolver::UpdateFrictionVelocity() {
  if (options_.model != TurbulenceModel::kKEpsilon) return;
  // u_tau = sqrt(|tau_w|) of each wall face (nondimensional, rho = 1).
  for (int i = grid_.trailing_edge_lower(); i < grid_.trailing_edge_upper(); ++i)
    wall_friction_velocity_[i] = std::sqrt(WallViscousFlux(i).tail<2>().norm());
}

void FlowSolver::TurbulenceIteration(double cfl, std::array<double, 2>* residual) {
  // Chien's k-eps (history, 2026-12-13). It did not converge here at first: on NACA 0012 at Re
  // 1e6, 5 deg (the CI grid of tests/cfd/solver_turbulence_test.cc) it diverged in 24
  // iterations at CFL 200 and in 431 at CFL 5, nu_t/nu -> 1e8-1e12 in the leading-edge region
  // (on NACA 0015 at Re 2.55e5 it burst to nu_t/nu ~ 700 and collapsed, for any CFL). Tried
  // first without success (another helper): a coupled 2 x 2 block line solve with
  // TurbulenceSource::jacobian (exact Newton block, or the stable-sign one), pseudo-time steps
  // limited to k/eps, step growth limits, relaxed nu_t and u_tau, 100-1000 times the free-stream
  // turbulence. What was wrong, in the order found (NACA 0012 case above unless stated):
  //  1. No production limiter: the impulsive start's strain at the nose made P/eps ~ 100, and the
  //     point-implicit k update (Patankar, k_new ~ k P/eps at large steps) multiplied k by it per
  //     iteration. P <= 10 eps (turbulence.h) removed the divergence at iteration 24.
  //  2. eps~ collapsed to the floor in cells of the leading-edge region and at sharp eps~ fronts
  //     (explicit cross-diffusion, the diamond's node terms, asked for 1e9 times the cell's eps~;
  //     the 50 % step limit halved it every iteration) while k stayed: nu_t ~ k^2/eps~ ran away
  //     and took the diffusion coefficient with it. The realizability bound nu_t <= k/(sqrt(3) S)
  //     (turbulence.h) stopped it: no divergence, but the residual stalled at a drop of 4e-4 with
  //     the turbulence of the near wake and the trailing-edge cells oscillating. (Two-point
  //     diffusion without the cross terms for k-eps changed nothing there, CL by 0.07 %: not
  //     kept.) Turbulence CFL factor 0.2 converged it, slowly: an iteration instability.
  //  3. The eps~ sources used the k of the start of the iteration: at large steps the segregated
  //     pair amplifies (k eq. at frozen eps~ is unstable, dS_k/dk = 2 P/k > 0; its coupling to
  //     eps~ is what stabilises it). With the eps~ sources (and diffusion coefficients) at the new
  //     k (Gauss-Seidel between the equations, below): converged in 261 iterations at CFL 200.
  //  4. The wake-cut ghosts' points had f_mu = 0 (no friction velocity): the turbulent diffusion
  //     across the cut was halved. Now the partner cell's point (CL changed by 2e-5).
  //  5. Free stream: with SST's nu_t/nu = 1e-3 Chien's boundary layer stays laminar and separates
  //     (Re 1e6: CD 0.038, friction 0.0019, no steady state; NATA Re 2.55e5 likewise, as the
  //     laminar model there: CL -0.17 on the symmetric section at 0 deg, CD 0.030). Tu 0.5 %,
  //     nu_t/nu = 10 converged Re 1e6 (812 iterations before 4., CL 0.5395, CD 0.01064) but not
  //     the NATA case at 4 deg (transitional, laminar separation; residual drop 0.86 after 3000
  //     iterations; Tu 1 %, nu_t/nu 10: 2.4e-4). Default now Tu 1 %, nu_t/nu = 100 (turbulence.h).
  // Measured after 1-5 (one thread): NACA 0012 Re 1e6 5 deg, 160 x 40: 333 iterations, CL
  // 0.5343, CD 0.01389 (SA 240, 0.5258, 0.01332). NATA (NACA 0015, Re 2.55e5, 300 x 40) and
  // NACA 0012 at Re 6e6: studies/cfd-validation/RESULTS.md, "k-epsilon".
  // Unsteady (dual time). Until 2026-12-14 the inner iterations stalled on the seed grid (194 of
  // 200 forced-pitch steps at cfd.max_inner = 30; studies/cfd-validation/ke-unsteady.md): the
  // residual left was at the upper trailing edge, cells (249-250, 8-15), where the physical time
  // term does not help (cells ~5e-7 in area, V/dtau at CFL 200 ~10 times 3 V/(2 dt)); the mean
  // flow alone and the turbulence alone each converged, together they did not. Two causes, two
  // changes (k-eps in dual time only; steady iterations and the other models unchanged):
  //  a. The non-local loop through u_tau: Chien's f_mu ~ 0.0115 y+ (0.03-0.3) of the cells above
  //     the TE follows u_tau of the TE faces, whose wall shear follows their nu_t; u_tau of the
  //     upper TE face swung 3.8e-3 .. 8.9e-3 within a step, and on the 220 x 22 test grid some
  //     steps did not converge in 300 inner iterations. Under-relaxing u_tau or nu_t, more
  //     turbulence sweeps per iteration, a smaller turbulence CFL, CFL 5-1000: no help. Now u_tau
  //     is that of the converged last time level W^n for the whole step (MoveGrid): lagged by
  //     one step, an O(dt) change of the time discretisation of the damping functions only,
  //     none in a steady flow. (Extrapolated to 2 u^n - u^(n-1): worse, 2 of 20 at the cap.)
  //  b. The two halves of the line sweeps met at the upper TE (BuildLineUnits): the columns on
  //     either side of the TE's i-face, its strongest coupling, saw each other only between
  //     sweeps. In dual time both TEs are now in one half.
  // Test grid (tests/cfd/unsteady_test.cc, 20 steps): 14 of 20 steps at the cap before; a alone
  // 7, b alone 8, both 0 (mean 16.1 inner iterations, with nu_t refreshed at the step's start).
  residual->fill(0.0);
  const int nt = TurbulenceVariableCount(options_.model);
  if (nt == 0) return;
  ComputeCellGradients();
  const double cfl_t = cfl * options_.turbulence_cfl_factor;
  const TurbulenceState t_inf = FreeStreamValues(options_.model, nu_);
  // Scalar implicit equation per variable, solved one after the other:
  //   (V / dtau + sum_faces a_own - V implicit) dt_c + sum_nb a_nb dt_nb = -R_c.
  std::vector<double> res(ni_ * nj_), diag(ni_ * nj_), aw(ni_ * nj_), ae(ni_ * nj_), as(ni_ * nj_),
      an(ni_ * nj_);
  std::vector<TurbulencePoint> points(ni_ * nj_);
  // k-eps: u_tau of the current mean flow; in dual time it is that of the last time level,
  // set once per step by MoveGrid (see the history above).
  if (!unsteady_) UpdateFrictionVelocity();
#pragma omp parallel for num_threads(options_.threads) schedule(static)
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      TurbulencePoint& pt = points[i + ni_ * j];
      const int c = P(i, j);
      pt.t = t_[c];
      pt.grad_t = grad_t_[c];
      pt.grad_u = grad_u_[c];
      pt.nu = nu_;
      pt.wall_distance = wall_distance_(i, j);
      pt.friction_velocity = wall_friction_velocity_[nearest_wall_[i + ni_ * j]];
    }
  auto point_of = [&](int i, int j) -> TurbulencePoint {
    if (i >= 0 && i < ni_ && j >= 0 && j < nj_) return points[i + ni_ * j];
    // k-eps: across the wake cut the partner cell itself (its f_mu and realizability bound, not
    // the far-field stand-in's f_mu = 0, which halved the turbulent diffusion across the cut).
    if (options_.model == TurbulenceModel::kKEpsilon && j < 0 && grid_.IsWakeCutFace(i))
      return points[grid_.WakeCellPartner(i) + ni_ * (-1 - j)];
    TurbulencePoint pt;
    pt.t = t_[P(i, j)];
    pt.nu = nu_;
    pt.wall_distance = 1.0;
    return pt;
  };

  for (int k = 0; k < nt; ++k) {
#pragma omp parallel for num_threads(options_.threads) schedule(static)
    for (int j = 0; j < nj_; ++j)
      for (int i = 0; i < ni_; ++i) {
        const int c = P(i, j), q = i + ni_ * j;
        const TurbulencePoint& pc = points[q];
        const TurbulenceSource src = ComputeSource(options_.model, pc);
        double r = -src.source[k] * volume_[c];
        double d = 0.0;
        double rho = 0.0;  // For the local time step.
        // Faces: (neighbour, outward scaled normal, unit normal, length, diamond or wall flag).
        auto face = [&](int ni_nb, int nj_nb, const Eigen::Vector2d& n_out, double len, double vg,
                        double* a_nb, bool wall, bool farfield, const DiamondWeights* dia, int na_i,
                        int na_j, int nb_i, int nb_j, bool dia_left_is_cell) {
          const int nb = P(ni_nb, nj_nb);
          const double un = 0.5 * (w_[c].tail<2>() + w_[nb].tail<2>()).dot(n_out) - vg;
          double a_own = 0.0, a_other = 0.0;
          if (!wall) {
            // First-order upwind convection.
            r += len * (std::max(un, 0.0) * t_[c][k] + std::min(un, 0.0) * t_[nb][k]);
            a_own += len * std::max(un, 0.0);
            a_other += len * std::min(un, 0.0);
          }
          rho += std::abs(un) * len;
          if (farfield) {
            *a_nb = 0.0;
            d += a_own;
            return;
          }
          // Diffusion: - D grad t . n_out len.
          TurbulencePoint pn = point_of(ni_nb, nj_nb);
          if (wall) {  // The wall point itself (turbulence.h).
            pn.t = WallValues(options_.model, nu_, wall_distance_(i, 0));
            pn.wall_distance = 0.0;
          }
          const double dif = DiffusionCoefficient(options_.model, k, pc, pn);
          double gn, w_c, w_nb;
          if (wall) {
            const double tw = WallValues(options_.model, nu_, wall_distance_(i, 0))[k];
            const Eigen::Vector2d wr =
                dia->right;  // Cell weight of the half-diamond (n into fluid).
            // n_out = -n_wall: grad t . n_out = -(wr . n_wall)(t_c - t_w).
            gn = -(wr.dot(-n_out)) * (t_[c][k] - tw);
            w_c = -(wr.dot(-n_out));
            w_nb = 0.0;
          } else {
            const double qa = NodeTurbulence(na_i, na_j, k), qb = NodeTurbulence(nb_i, nb_j, k);
            const Eigen::Vector2d g = dia_left_is_cell
                                          ? FaceGradient(*dia, t_[c][k], t_[nb][k], qa, qb)
                                          : FaceGradient(*dia, t_[nb][k], t_[c][k], qa, qb);
            gn = g.dot(n_out);
            const Eigen::Vector2d wc = dia_left_is_cell ? dia->left : dia->right;
            const Eigen::Vector2d wn = dia_left_is_cell ? dia->right : dia->left;
            w_c = wc.dot(n_out);
            w_nb = wn.dot(n_out);
          }
          r -= dif * gn * len;
          a_own -= dif * w_c * len;
          a_other -= dif * w_nb * len;
          rho += 2.0 * dif * len * len / volume_[c];
          d += a_own;
          *a_nb = a_other;
        };
        double dummy = 0.0;
        const int fe = i + 1 + (ni_ + 1) * j, fw = i + (ni_ + 1) * j;
        const int fn = i + ni_ * (j + 1), fs = i + ni_ * j;
        face(i + 1, j, normal_i_[fe], length_i_[fe], vg_i_[fe], i + 1 < ni_ ? &ae[q] : &dummy,
             false, i + 1 == ni_, &diamond_i_[fe], i + 1, j, i + 1, j + 1, true);
        face(i - 1, j, -normal_i_[fw], length_i_[fw], -vg_i_[fw], i > 0 ? &aw[q] : &dummy, false,
             i == 0, &diamond_i_[fw], i, j, i, j + 1, false);
        face(i, j + 1, normal_j_[fn], length_j_[fn], vg_j_[fn], j + 1 < nj_ ? &an[q] : &dummy,
             false, j + 1 == nj_, &diamond_j_[fn], i, j + 1, i + 1, j + 1, true);
        const bool wall = j == 0 && IsWall(i);
        face(i, j - 1, -normal_j_[fs], length_j_[fs], -vg_j_[fs], &as[q], wall, false,
             &diamond_j_[fs], i, j, i + 1, j, false);
        if (i + 1 == ni_) ae[q] = 0.0;
        if (i == 0) aw[q] = 0.0;
        if (j + 1 == nj_) an[q] = 0.0;
        if (wall) as[q] = 0.0;
        const double dtau = cfl_t * volume_[c] / (0.5 * rho + 1e-300);
        diag[q] = volume_[c] / dtau + d - volume_[c] * src.implicit[k];
        if (unsteady_) {  // Physical time term, BDF2 (BDF1 on the first step), as the mean flow.
          const double vt = volume_[c] * t_[c][k];
          r += bdf2_
                   ? (3.0 * vt - 4.0 * volume_n_[c] * t_n_[c][k] + volume_nm1_[c] * t_nm1_[c][k]) /
                         (2.0 * dual_.dt)
                   : (vt - volume_n_[c] * t_n_[c][k]) / dual_.dt;
          diag[q] += TimeCoefficient() * volume_[c];
        }
        res[q] = r;
      }
    // Line solves along the same units as the mean flow (scalar Thomas), symmetric
    // Gauss-Seidel over the units, the two halves of the C in parallel.
    std::vector<double> dt(ni_ * nj_, 0.0), snapshot;
    auto solve_unit = [&](int u, int part, std::vector<double>& cp, std::vector<double>& dp) {
      const LineUnit& line = units_[u];
      const int n = static_cast<int>(line.cells.size());
      cp.resize(n);
      dp.resize(n);
      auto value = [&](int ii, int jj) {
        return column_part_[ii] == part ? dt[ii + ni_ * jj] : snapshot[ii + ni_ * jj];
      };
      for (int m = 0; m < n; ++m) {
        const LineCell& lc = line.cells[m];
        const int q = lc.i + ni_ * lc.j;
        double b = -res[q];
        if (lc.i > 0) b -= aw[q] * value(lc.i - 1, lc.j);
        if (lc.i + 1 < ni_) b -= ae[q] * value(lc.i + 1, lc.j);
        const double sub = m > 0 ? (lc.down ? an[q] : as[q]) : 0.0;
        const double sup = lc.down ? as[q] : an[q];
        const double piv = diag[q] - (m > 0 ? sub * cp[m - 1] : 0.0);
        cp[m] = sup / piv;
        dp[m] = (b - (m > 0 ? sub * dp[m - 1] : 0.0)) / piv;
      }
      for (int m = n - 2; m >= 0; --m) dp[m] -= cp[m] * dp[m + 1];
      for (int m = 0; m < n; ++m) dt[line.cells[m].i + ni_ * line.cells[m].j] = dp[m];
    };
    for (int sweep = 0; sweep < options_.linear_sweeps; ++sweep) {
      snapshot = dt;
#pragma omp parallel num_threads(options_.threads)
      {
        std::vector<double> cp, dp;
#pragma omp for schedule(static, 1)
        for (int part = 0; part < 2; ++part) {
          const std::vector<int>& order = part_units_[part];
          for (int u : order) solve_unit(u, part, cp, dp);
          for (auto it = order.rbegin(); it != order.rend(); ++it) solve_unit(*it, part, cp, dp);
        }
      }
    }
    double sum2 = 0.0;
    const double floor = 1e-12 * std::max(std::abs(t_inf[k]), 1e-20);
    for (int j = 0; j < nj_; ++j)
      for (int i = 0; i < ni_; ++i) {
        const int q = i + ni_ * j;
        sum2 += std::pow(res[q] / volume_[P(i, j)], 2);
        double& v = t_[P(i, j)][k];
        // Positivity: never more than a 50 % decrease in one step, never below the floor.
        v = std::max(v + std::max(dt[q], -0.5 * v),
                     options_.model == TurbulenceModel::kSpalartAllmaras ? 0.0 : floor);
      }
    (*residual)[k] = std::sqrt(sum2 / (ni_ * nj_));
    FillGhosts();
    // k-eps: the eps~ sources see the new k (Gauss-Seidel between the two equations).
    if (options_.model == TurbulenceModel::kKEpsilon)
      for (int q = 0; q < ni_ * nj_; ++q) points[q].t[k] = t_[P(q % ni_, q / ni_)][k];
  }
  UpdateEddyViscosity();
}

IterationRecord FlowSolver::Iterate(double cfl) {
  IterationRecord rec;
  rec.cfl = cfl;
  FillGhosts();
  AssembleMeanFlow(true);
  if (unsteady_) AddMeanFlowTimeTerms();
  double s2[3] = {0, 0, 0};
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i)
      for (int e = 0; e < 3; ++e) s2[e] += std::pow(res_[P(i, j)][e] / volume_[P(i, j)], 2);
  for (int e = 0; e < 3; ++e) rec.residual[e] = std::sqrt(s2[e] / (ni_ * nj_));
  ComputeTimeSteps(cfl);
  SolveMeanFlowLines();
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) w_[P(i, j)] += dw_[P(i, j)];
  FillGhosts();
  TurbulenceIteration(cfl, &rec.turbulence_residual);
  const Loads loads = ComputeLoads();
  rec.cl = loads.cl;
  rec.cd = loads.cd;
  rec.cm = loads.cm;
  if (options_.point_vortex && std::isfinite(loads.cl)) circulation_ = 0.5 * loads.cl;
  return rec;
}

Eigen::MatrixXd FlowSolver::Residual() {
  FillGhosts();
  UpdateEddyViscosity();
  AssembleMeanFlow(false);
  if (unsteady_) AddMeanFlowTimeTerms();
  Eigen::MatrixXd r(ni_ * nj_, 3);
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) r.row(i + ni_ * j) = res_[P(i, j)].transpose();
  return r;
}

namespace {

// "halved 3 times on stalls, to 25" / "halved 1 times on stalls, the last undone (it did not
// help), to 50".
std::string CeilingHistory(const CflCeiling& c, const SolverOptions& o) {
  return fmt::format("halved {} times on stalls{}, to {:.3g}", c.cuts(),
                     c.undone() > 0 ? ", the last undone (it did not help)" : "",
                     std::max(o.cfl_start, c.factor() * o.cfl_max));
}

}  // namespace

StallControl ParseStallControl(const std::string& name, const std::string& where) {
  for (StallControl c : {StallControl::kAuto, StallControl::kJudged, StallControl::kEveryStall,
                         StallControl::kOff}) {
    if (name == ToString(c)) return c;
  }
  throw InputError(where, "'" + name +
                              "' is not a stall control; accepted: auto (by model), judged, "
                              "every-stall, off");
}

std::string ToString(StallControl control) {
  switch (control) {
    case StallControl::kAuto:
      return "auto";
    case StallControl::kJudged:
      return "judged";
    case StallControl::kEveryStall:
      return "every-stall";
    case StallControl::kOff:
      return "off";
  }
  LCOKIT_CHECK_MSG(false, "unknown StallControl");
  return "";
}

StallControl ResolveStallControl(StallControl control, TurbulenceModel model) {
  if (control != StallControl::kAuto) return control;
  switch (model) {
    case TurbulenceModel::kEuler:
      return StallControl::kOff;
    case TurbulenceModel::kKEpsilon:
      return StallControl::kEveryStall;
    default:
      return StallControl::kJudged;
  }
}

CflCeiling::CflCeiling(int start, double min_factor, StallControl rule)
    : start_(start), min_factor_(min_factor), rule_(rule) {
  LCOKIT_CHECK_MSG(rule != StallControl::kAuto, "CflCeiling needs a resolved StallControl");
}

bool CflCeiling::Update(int it, double total) {
  if (it < start_ || rule_ == StallControl::kOff) return false;
  if (total > previous_) ++rises_;
  previous_ = total;
  window_min_ = std::min(window_min_, total);
  if ((it - start_ + 1) % kWindow != 0) return false;
  // Progress of the window: its smallest residual over the previous window's (0 for the first).
  const double ratio = std::isfinite(previous_window_min_) ? window_min_ / previous_window_min_
                                                            : 0.0;
  const bool stalled = ratio > 0.7;
  const bool every_stall = rule_ == StallControl::kEveryStall;
  const bool oscillating = every_stall || rises_ >= kWindow / 10;
  previous_window_min_ = window_min_;
  window_min_ = std::numeric_limits<double>::infinity();
  rises_ = 0;
  if (pending_ && !every_stall) {
    pending_ = false;
    if (stalled && ratio > ratio_at_cut_ - 0.05) {
      // The halving did not end the stall nor ease it: not the CFL's. Undone, for good.
      factor_ *= 2.0;
      ++undone_;
      return false;
    }
  }
  if (undone_ > 0 || !stalled || !oscillating || factor_ <= min_factor_) return false;
  factor_ *= 0.5;
  ++cuts_;
  pending_ = true;
  ratio_at_cut_ = ratio;
  return true;
}

SteadySummary FlowSolver::SolveSteady(const std::function<void(const IterationRecord&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  SteadySummary s;
  std::array<double, 3> reference = inherited_reference_;  // Zero unless warm-started.
  double first_total = 0.0;
  double cfl_factor = 1.0, previous_total = 0.0;
  const SolverOptions& o = options_;
  CflCeiling ceiling(o.cfl_ramp_iterations + 1, o.cfl_start / o.cfl_max,
                     ResolveStallControl(o.stall_control, o.model));
  for (int it = 1; it <= o.max_iterations; ++it) {
    const double ramp = std::min(1.0, (it - 1.0) / o.cfl_ramp_iterations);
    const double cfl = std::max(
        o.cfl_start,
        ceiling.factor() * cfl_factor * o.cfl_start * std::pow(o.cfl_max / o.cfl_start, ramp));
    IterationRecord rec = Iterate(cfl);
    rec.iteration = it;
    s.history.push_back(rec);
    s.iterations = it;
    if (progress) progress(rec);
    const double total = rec.residual[0] + rec.residual[1] + rec.residual[2];
    if (it <= 5)
      for (int e = 0; e < 3; ++e) reference[e] = std::max(reference[e], rec.residual[e]);
    if (it == 1) first_total = total;
    // Divergence: NaN anywhere, or blow-up.
    const bool finite = std::isfinite(total) && std::isfinite(rec.cl);
    int bad_i = -1, bad_j = -1;
    if (!finite || NonFiniteCell(&bad_i, &bad_j) ||
        total > o.divergence_factor * std::max(first_total, 1e-300)) {
      const bool bad_state = WorstCell(&bad_i, &bad_j);
      s.status = SteadySummary::Status::kDiverged;
      const Eigen::Vector2d x = centre_[P(bad_i, bad_j)];
      s.message = fmt::format(
          "diverged at iteration {} ({}): cell ({}, {}) at x/c = {:.4f}, y/c = {:.4f}", it,
          finite && !bad_state ? "residual blow-up" : "NaN/Inf", bad_i, bad_j, x.x(), x.y());
      break;
    }
    // CFL control: back off when the residual jumps, recover slowly.
    if (it > 1 && total > 2.0 * previous_total)
      cfl_factor = std::max(0.1, 0.5 * cfl_factor);
    else
      cfl_factor = std::min(1.0, 1.05 * cfl_factor);
    previous_total = total;
    ceiling.Update(it, total);
    // Convergence.
    double drop = 0.0;
    for (int e = 0; e < 3; ++e)
      drop = std::max(drop, rec.residual[e] / std::max(reference[e], 1e-300));
    s.residual_drop = drop;
    const bool tiny = total < 1e-13;
    bool loads_steady = false;
    if (it > o.load_window) {
      const IterationRecord& old = s.history[s.history.size() - 1 - o.load_window];
      double worst = 0.0;
      for (size_t k = s.history.size() - o.load_window; k < s.history.size(); ++k) {
        const IterationRecord& h = s.history[k];
        worst = std::max(
            {worst, std::abs(h.cl - old.cl), std::abs(h.cd - old.cd), std::abs(h.cm - old.cm)});
      }
      loads_steady = worst < o.load_tolerance;
    }
    if (tiny || (drop < o.residual_drop && loads_steady)) {
      s.status = SteadySummary::Status::kConverged;
      s.message = fmt::format(
          "converged in {} iterations: residual drop {:.2e}, CL {:.5f}, CD {:.5f}, CM {:.5f}{}", it,
          drop, rec.cl, rec.cd, rec.cm,
          ceiling.cuts() > 0 ? fmt::format(" (CFL ceiling {})", CeilingHistory(ceiling, o)) : "");
      break;
    }
  }
  steady_reference_ = reference;
  if (s.status == SteadySummary::Status::kNoConvergence)
    s.message = fmt::format(
        "not converged in {} iterations: residual drop {:.2e} (wanted {:.1e}){}", s.iterations,
        s.residual_drop, o.residual_drop,
        ceiling.cuts() > 0 ? fmt::format("; CFL ceiling {}", CeilingHistory(ceiling, o)) : "");
  s.loads = ComputeLoads();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

bool FlowSolver::NonFiniteCell(int* bad_i, int* bad_j) const {
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i)
      if (!Finite(w_[P(i, j)]) || !std::isfinite(t_[P(i, j)][0]) ||
          !std::isfinite(t_[P(i, j)][1])) {
        *bad_i = i;
        *bad_j = j;
        return true;
      }
  return false;
}

bool FlowSolver::WorstCell(int* bad_i, int* bad_j) const {
  if (NonFiniteCell(bad_i, bad_j)) return true;
  double worst = -1.0;
  *bad_i = *bad_j = 0;
  for (int j = 0; j < nj_; ++j)
    for (int i = 0; i < ni_; ++i) {
      const double v = res_[P(i, j)].norm() / volume_[P(i, j)];
      if (!(v <= worst)) {
        worst = v;
        *bad_i = i;
        *bad_j = j;
        if (!std::isfinite(v)) return false;
      }
    }
  return false;
}

Loads FlowSolver::ComputeLoads(const Eigen::Vector2d& reference) const {
  Eigen::Vector2d fp = Eigen::Vector2d::Zero(), ff = Eigen::Vector2d::Zero();
  double mz = 0.0;
  for (int i = grid_.trailing_edge_lower(); i < grid_.trailing_edge_upper(); ++i) {
    const int f = i;  // j = 0 face.
    const Eigen::Vector2d n = normal_j_[f];
    const double len = length_j_[f];
    const Eigen::Vector3d& w0 = w_[P(i, 0)];
    const Eigen::Vector2d dfp = -w0[0] * n * len;
    const Eigen::Vector2d dff = WallViscousFlux(i).tail<2>() * len;
    fp += dfp;
    ff += dff;
    const Eigen::Vector2d r = 0.5 * (grid_.node(i, 0) + grid_.node(i + 1, 0)) - reference;
    mz += Cross(r, dfp + dff);
  }
  Loads l;
  const Eigen::Vector2d lift_dir(-u_inf_.y(), u_inf_.x());
  const Eigen::Vector2d f = fp + ff;
  l.cx = 2.0 * f.x();
  l.cy = 2.0 * f.y();
  l.cl = 2.0 * f.dot(lift_dir);
  l.cd = 2.0 * f.dot(u_inf_);
  l.cd_pressure = 2.0 * fp.dot(u_inf_);
  l.cd_friction = 2.0 * ff.dot(u_inf_);
  l.cm = -2.0 * mz;
  return l;
}

WallDistribution FlowSolver::ComputeWallDistribution() const {
  WallDistribution d;
  const int tel = grid_.trailing_edge_lower(), teu = grid_.trailing_edge_upper();
  for (int i = tel; i < teu; ++i) {
    const Eigen::Vector2d a = grid_.node(i, 0), b = grid_.node(i + 1, 0);
    const Eigen::Vector2d mid = 0.5 * (a + b);
    Eigen::Vector2d t = (b - a).normalized();
    if (t.x() < 0.0) t = -t;
    const Eigen::Vector3d& w0 = w_[P(i, 0)];
    const double tau_t = WallViscousFlux(i).tail<2>().dot(t);
    d.x.push_back(mid.x());
    d.y.push_back(mid.y());
    d.cp.push_back(2.0 * w0[0]);
    d.cf.push_back(2.0 * tau_t);
    d.y_plus.push_back(viscous() ? wall_distance_(i, 0) * std::sqrt(std::abs(tau_t)) / nu_ : 0.0);
    d.upper.push_back(2 * i >= tel + teu);
  }
  return d;
}

}  // namespace lcokit::cfd
