#include "lcokit/cfd/grid.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "lcokit/core/error.h"

namespace lcokit::cfd {

void GridOptions::Validate() const {
  if (ni < 8) throw InputError("ni", fmt::format("{} cells around the C: need at least 8", ni));
  if (nj < 4) throw InputError("nj", fmt::format("{} cells normal to the wall: need at least 4", nj));
  if (airfoil_cells < 4 || airfoil_cells % 2 != 0) {
    throw InputError("airfoil_cells",
                     fmt::format("{} cells on the airfoil: need an even number >= 4", airfoil_cells));
  }
  if (airfoil_cells >= ni || (ni - airfoil_cells) % 2 != 0) {
    throw InputError("airfoil_cells",
                     fmt::format("{} cells on the airfoil with ni = {}: need fewer than ni, with "
                                 "ni - airfoil_cells even (the wake cells on each side)",
                                 airfoil_cells, ni));
  }
  if (!(farfield > 1.0) || !std::isfinite(farfield)) {
    throw InputError("farfield", fmt::format("{} chords: the far-field radius must be finite and > 1", farfield));
  }
  if (!(wall_spacing > 0.0) || !std::isfinite(wall_spacing)) {
    throw InputError("wall_spacing", fmt::format("{} chords: the wall spacing must be finite and > 0", wall_spacing));
  }
  if (wall_spacing * nj >= farfield - 0.5) {
    throw InputError("wall_spacing",
                     fmt::format("{} chords times nj = {} cells exceeds the distance to the far field "
                                 "({} chords): the cells could not grow outwards",
                                 wall_spacing, nj, farfield - 0.5));
  }
  if (!(chord > 0.0) || !std::isfinite(chord)) {
    throw InputError("chord", fmt::format("{} m: the chord must be finite and > 0", chord));
  }
  if (smoothing_iterations < 0) {
    throw InputError("smoothing_iterations", fmt::format("{}: must be >= 0", smoothing_iterations));
  }
  if (!(smoothing_tolerance > 0.0)) {
    throw InputError("smoothing_tolerance", fmt::format("{}: must be > 0", smoothing_tolerance));
  }
  if (!(relaxation > 0.0 && relaxation < 2.0)) {
    throw InputError("relaxation", fmt::format("{}: the SOR factor must be in (0, 2)", relaxation));
  }
}

StructuredGrid::StructuredGrid(int ni, int nj, int wake_cells)
    : ni_(ni), nj_(nj), wake_cells_(wake_cells), x_(Eigen::MatrixXd::Zero(ni + 1, nj + 1)),
      y_(Eigen::MatrixXd::Zero(ni + 1, nj + 1)) {
  LCOKIT_CHECK(ni >= 1 && nj >= 1 && wake_cells >= 0 && 2 * wake_cells < ni);
}

Eigen::Vector2d StructuredGrid::CellCentre(int i, int j) const {
  // Centroid of the quadrilateral: area-weighted centroids of its two triangles.
  const Eigen::Vector2d a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double a1 = 0.5 * cross(b - a, c - a), a2 = 0.5 * cross(c - a, d - a);
  const double total = a1 + a2;
  if (std::abs(total) < 1e-300) return 0.25 * (a + b + c + d);
  return (a1 * (a + b + c) + a2 * (a + c + d)) / (3.0 * total);
}

double StructuredGrid::CellArea(int i, int j) const {
  const double dx1 = x_(i + 1, j + 1) - x_(i, j), dy1 = y_(i + 1, j + 1) - y_(i, j);
  const double dx2 = x_(i, j + 1) - x_(i + 1, j), dy2 = y_(i, j + 1) - y_(i + 1, j);
  return 0.5 * (dx1 * dy2 - dy1 * dx2);
}

Eigen::Vector2d StructuredGrid::IFaceNormal(int i, int j) const {
  const double dx = x_(i, j + 1) - x_(i, j), dy = y_(i, j + 1) - y_(i, j);
  return {dy, -dx};
}

Eigen::Vector2d StructuredGrid::JFaceNormal(int i, int j) const {
  const double dx = x_(i + 1, j) - x_(i, j), dy = y_(i + 1, j) - y_(i, j);
  return {-dy, dx};
}

std::vector<double> GeometricDistribution(int n, double first, double total) {
  LCOKIT_CHECK(n >= 1 && first > 0.0 && total > 0.0);
  // Sum of the n cells relative to the first: (q^n - 1) / (q - 1), increasing in q.
  auto length = [n](double q) {
    if (std::abs(q - 1.0) < 1e-12) return static_cast<double>(n);
    return (std::pow(q, n) - 1.0) / (q - 1.0);
  };
  const double target = total / first;
  double lo = 1e-6, hi = 2.0;
  while (length(hi) < target) hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (length(mid) < target ? lo : hi) = mid;
  }
  const double q = 0.5 * (lo + hi);
  std::vector<double> s(n + 1, 0.0);
  double step = first;
  for (int k = 1; k <= n; ++k) {
    s[k] = s[k - 1] + step;
    step *= q;
  }
  // Remove the bisection's residue from all but the first cell (exact first and total).
  const double scale = (total - first) / (s[n] - first);
  for (int k = 2; k <= n; ++k) s[k] = first + (s[k] - first) * scale;
  s[n] = total;
  return s;
}

// Ratio q > 0 with (q^n - 1) / (q - 1) = target (n cells of a geometric distribution whose
// total is target times the first): Newton from `guess` (bisection's bracket if guess <= 0).
double GeometricRatio(int n, double target, double guess) {
  auto f = [n, target](double q, double* df) {
    if (std::abs(q - 1.0) < 1e-9) {
      *df = 0.5 * n * (n - 1);
      return n - target;
    }
    const double qn = std::pow(q, n);
    *df = (n * qn / q * (q - 1.0) - (qn - 1.0)) / ((q - 1.0) * (q - 1.0));
    return (qn - 1.0) / (q - 1.0) - target;
  };
  double lo = 1e-6, hi = 2.0, df = 0.0;
  while (f(hi, &df) < 0.0) hi *= 2.0;
  double q = guess > lo && guess < hi ? guess : 0.5 * (lo + hi);
  for (int k = 0; k < 200; ++k) {
    const double r = f(q, &df);
    (r < 0.0 ? lo : hi) = q;
    double next = q - r / df;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect.
    if (std::abs(next - q) <= 1e-15 * q) return next;
    q = next;
  }
  return q;
}

std::string ToString(GridSummary::Status status) {
  switch (status) {
    case GridSummary::Status::kConverged: return "converged";
    case GridSummary::Status::kNoConvergence: return "no_convergence";
    case GridSummary::Status::kDiverged: return "diverged";
    case GridSummary::Status::kNotSmoothed: return "not_smoothed";
  }
  return "?";
}

namespace {

double DeviationDeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na == 0.0 || nb == 0.0) return 90.0;
  const double c = std::min(1.0, std::abs(a.dot(b)) / (na * nb));
  return std::asin(c) * 180.0 / M_PI;
}

// One point along the front part of the far field (from (chord, -R) through (x0 - R, 0) to
// (chord, R)), at arc length d.
Eigen::Vector2d FrontFarField(double d, double chord, double radius) {
  const double x0 = 0.5 * chord, straight = chord - x0;
  if (d <= straight) return {chord - d, -radius};
  if (d <= straight + M_PI * radius) {
    const double theta = (d - straight) / radius;
    return {x0 - radius * std::sin(theta), -radius * std::cos(theta)};
  }
  return {x0 + (d - straight - M_PI * radius), radius};
}

// Thomas algorithm on unknowns 1..n-2 of a, b, c (sub, diagonal, super) with right-hand sides
// rx, ry (boundary terms already moved there); the solution overwrites rx, ry.
void SolveTridiagonal(int first, int last, std::vector<double>& a, std::vector<double>& b,
                      const std::vector<double>& c, std::vector<double>& rx, std::vector<double>& ry) {
  for (int k = first + 1; k <= last; ++k) {
    const double m = a[k] / b[k - 1];
    b[k] -= m * c[k - 1];
    rx[k] -= m * rx[k - 1];
    ry[k] -= m * ry[k - 1];
  }
  rx[last] /= b[last];
  ry[last] /= b[last];
  for (int k = last - 1; k >= first; --k) {
    rx[k] = (rx[k] - c[k] * rx[k + 1]) / b[k];
    ry[k] = (ry[k] - c[k] * ry[k + 1]) / b[k];
  }
}

// Discrete elliptic equation at node (i, j) (unit computational spacing): the coefficients of
// the j-1 / j+1 neighbours (sj, nj_), i-1 / i+1 (wi, ei), the centre, and the explicit parts.
struct Stencil {
  double west, east, south, north, centre;
  double cross_x, cross_y;  // -2 beta r_xieta.
};

Stencil StencilAt(const StructuredGrid& g, const Eigen::MatrixXd& phi, const Eigen::MatrixXd& psi,
                  int i, int j) {
  const double x_xi = 0.5 * (g.x(i + 1, j) - g.x(i - 1, j)), y_xi = 0.5 * (g.y(i + 1, j) - g.y(i - 1, j));
  const double x_eta = 0.5 * (g.x(i, j + 1) - g.x(i, j - 1)), y_eta = 0.5 * (g.y(i, j + 1) - g.y(i, j - 1));
  const double alpha = x_eta * x_eta + y_eta * y_eta;
  const double beta = x_xi * x_eta + y_xi * y_eta;
  const double gamma = x_xi * x_xi + y_xi * y_xi;
  const double x_xieta = 0.25 * ((g.x(i + 1, j + 1) - g.x(i + 1, j - 1)) - (g.x(i - 1, j + 1) - g.x(i - 1, j - 1)));
  const double y_xieta = 0.25 * ((g.y(i + 1, j + 1) - g.y(i + 1, j - 1)) - (g.y(i - 1, j + 1) - g.y(i - 1, j - 1)));
  return {alpha * (1.0 - 0.5 * phi(i, j)), alpha * (1.0 + 0.5 * phi(i, j)),
          gamma * (1.0 - 0.5 * psi(i, j)), gamma * (1.0 + 0.5 * psi(i, j)),
          -2.0 * (alpha + gamma), -2.0 * beta * x_xieta, -2.0 * beta * y_xieta};
}

// One line-SOR sweep of the elliptic system, implicit along j (each i-column solved at once)
// or along i; returns the max node update relative to the local j-spacing.
double Sweep(StructuredGrid& g, const Eigen::MatrixXd& phi, const Eigen::MatrixXd& psi,
             double omega, const std::vector<int>& order, bool along_j, int first) {
  const int ni = g.ni(), nj = g.nj();
  const int n = std::max(ni, nj) + 1;
  std::vector<double> a(n), b(n), c(n), rx(n), ry(n);
  double worst = 0.0;
  auto relax = [&](int i, int j, double xs, double ys) {
    const double dx = omega * (xs - g.x(i, j)), dy = omega * (ys - g.y(i, j));
    const double size = std::hypot(g.x(i, j) - g.x(i, j - 1), g.y(i, j) - g.y(i, j - 1));
    worst = std::max(worst, std::hypot(dx, dy) / size);
    g.x(i, j) += dx;
    g.y(i, j) += dy;
  };
  if (along_j) {
    for (int i : order) {
      for (int j = first; j <= nj - 1; ++j) {
        const Stencil s = StencilAt(g, phi, psi, i, j);
        a[j] = s.south, c[j] = s.north, b[j] = s.centre;
        rx[j] = -(s.west * g.x(i - 1, j) + s.east * g.x(i + 1, j) + s.cross_x);
        ry[j] = -(s.west * g.y(i - 1, j) + s.east * g.y(i + 1, j) + s.cross_y);
      }
      rx[first] -= a[first] * g.x(i, first - 1), ry[first] -= a[first] * g.y(i, first - 1);
      rx[nj - 1] -= c[nj - 1] * g.x(i, nj), ry[nj - 1] -= c[nj - 1] * g.y(i, nj);
      SolveTridiagonal(first, nj - 1, a, b, c, rx, ry);
      for (int j = first; j <= nj - 1; ++j) relax(i, j, rx[j], ry[j]);
    }
  } else {
    for (int j = first; j <= nj - 1; ++j) {
      for (int i = 1; i <= ni - 1; ++i) {
        const Stencil s = StencilAt(g, phi, psi, i, j);
        a[i] = s.west, c[i] = s.east, b[i] = s.centre;
        rx[i] = -(s.south * g.x(i, j - 1) + s.north * g.x(i, j + 1) + s.cross_x);
        ry[i] = -(s.south * g.y(i, j - 1) + s.north * g.y(i, j + 1) + s.cross_y);
      }
      rx[1] -= a[1] * g.x(0, j), ry[1] -= a[1] * g.y(0, j);
      rx[ni - 1] -= c[ni - 1] * g.x(ni, j), ry[ni - 1] -= c[ni - 1] * g.y(ni, j);
      SolveTridiagonal(1, ni - 1, a, b, c, rx, ry);
      for (int i = 1; i <= ni - 1; ++i) relax(i, j, rx[i], ry[i]);
    }
  }
  return worst;
}

// Cells of g whose area is not positive (or not finite), as (i, j).
std::vector<std::pair<int, int>> FoldedCells(const StructuredGrid& g) {
  std::vector<std::pair<int, int>> folded;
  for (int i = 0; i < g.ni(); ++i) {
    for (int j = 0; j < g.nj(); ++j) {
      if (!(g.CellArea(i, j) > 0.0)) folded.emplace_back(i, j);
    }
  }
  return folded;
}

double MinArea(const StructuredGrid& g) {
  double a = 1e300;
  for (int i = 0; i < g.ni(); ++i) {
    for (int j = 0; j < g.nj(); ++j) {
      const double c = g.CellArea(i, j);
      a = std::isfinite(c) ? std::min(a, c) : c;
      if (!std::isfinite(a)) return a;
    }
  }
  return a;
}

// Fold repair (step 5 of grid.h). `g` is the smoothed grid with folded cells. The interior
// nodes within `radius` index steps (Chebyshev distance in (i, j)) of a node of a folded cell,
// except the first line off the wall (j = 1: the wall spacing stays exact), are relaxed by
// point-Jacobi iterations of the same elliptic equations (same control functions) without the
// wall-normal blend, the nodes outside the patch held fixed, until the update is below
// `tolerance` relative to the local j-spacing (at most 5000 iterations). Radius 2, 4, 8, ... up
// to 32; the first that leaves every cell of the grid positive is kept. Returns that radius and
// the number of nodes in the patch, or radius 0 (g unchanged) if none does. Jacobi (not
// Gauss-Seidel) so that the order of the nodes does not matter: a mirror-symmetric grid stays
// mirror-symmetric.
std::pair<int, int> RepairFolds(StructuredGrid& g, const Eigen::MatrixXd& phi, const Eigen::MatrixXd& psi,
                                const std::vector<std::pair<int, int>>& folded, double tolerance) {
  const int ni = g.ni(), nj = g.nj();
  // Chebyshev distance of every node to the folded cells' nodes: multi-source breadth-first
  // search over the 8 neighbours.
  const int unset = std::numeric_limits<int>::max();
  std::vector<int> dist((ni + 1) * (nj + 1), unset);
  auto at = [ni](int i, int j) { return j * (ni + 1) + i; };
  std::vector<std::pair<int, int>> front, next;
  for (const auto& [i, j] : folded) {
    for (int di = 0; di <= 1; ++di) {
      for (int dj = 0; dj <= 1; ++dj) {
        if (dist[at(i + di, j + dj)] == unset) {
          dist[at(i + di, j + dj)] = 0;
          front.emplace_back(i + di, j + dj);
        }
      }
    }
  }
  for (int d = 1; !front.empty(); ++d) {
    next.clear();
    for (const auto& [i, j] : front) {
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int a = i + di, b = j + dj;
          if (a < 0 || a > ni || b < 0 || b > nj || dist[at(a, b)] != unset) continue;
          dist[at(a, b)] = d;
          next.emplace_back(a, b);
        }
      }
    }
    front.swap(next);
  }
  const StructuredGrid smoothed = g;
  for (int radius = 2; radius <= 32; radius *= 2) {
    g = smoothed;
    std::vector<std::pair<int, int>> patch;
    for (int i = 1; i < ni; ++i) {
      for (int j = 2; j < nj; ++j) {
        if (dist[at(i, j)] <= radius) patch.emplace_back(i, j);
      }
    }
    std::vector<Eigen::Vector2d> update(patch.size());
    for (int it = 0; it < 5000; ++it) {
      double worst = 0.0;
      for (std::size_t k = 0; k < patch.size(); ++k) {
        const auto [i, j] = patch[k];
        const Stencil s = StencilAt(g, phi, psi, i, j);
        const Eigen::Vector2d rhs =
            -(s.west * g.node(i - 1, j) + s.east * g.node(i + 1, j) + s.south * g.node(i, j - 1) +
              s.north * g.node(i, j + 1) + Eigen::Vector2d(s.cross_x, s.cross_y));
        update[k] = rhs / s.centre;
      }
      for (std::size_t k = 0; k < patch.size(); ++k) {
        const auto [i, j] = patch[k];
        const double size = std::hypot(g.x(i, j) - g.x(i, j - 1), g.y(i, j) - g.y(i, j - 1));
        worst = std::max(worst, (update[k] - g.node(i, j)).norm() / size);
        g.x(i, j) = update[k].x();
        g.y(i, j) = update[k].y();
      }
      if (!std::isfinite(worst)) break;
      if (worst < tolerance) break;
    }
    if (MinArea(g) > 0.0) return {radius, static_cast<int>(patch.size())};
  }
  g = smoothed;
  return {0, 0};
}

}  // namespace

GridQuality MeasureQuality(const StructuredGrid& g) {
  GridQuality q;
  const int ni = g.ni(), nj = g.nj();
  q.min_area = 1e300;
  q.wall_spacing_min = 1e300;
  for (int i = g.trailing_edge_lower(); i <= g.trailing_edge_upper(); ++i) {
    const Eigen::Vector2d t0 = g.node(i + 1, 0) - g.node(i - 1, 0);
    const Eigen::Vector2d s0 = g.node(i, 1) - g.node(i, 0);
    q.wall_orthogonality = std::max(q.wall_orthogonality, DeviationDeg(t0, s0));
    if (nj >= 2) {
      const Eigen::Vector2d t1 = g.node(i + 1, 1) - g.node(i - 1, 1);
      const Eigen::Vector2d s1 = g.node(i, 2) - g.node(i, 1);
      q.first_line_orthogonality = std::max(q.first_line_orthogonality, DeviationDeg(t1, s1));
    }
    q.wall_spacing_min = std::min(q.wall_spacing_min, s0.norm());
    q.wall_spacing_max = std::max(q.wall_spacing_max, s0.norm());
  }
  for (int i = 1; i < ni; ++i) {
    for (int j = 1; j < nj; ++j) {
      q.max_skew = std::max(q.max_skew, DeviationDeg(g.node(i + 1, j) - g.node(i - 1, j),
                                                     g.node(i, j + 1) - g.node(i, j - 1)));
    }
  }
  Eigen::MatrixXd wi(ni, nj), hj(ni, nj);
  for (int i = 0; i < ni; ++i) {
    for (int j = 0; j < nj; ++j) {
      wi(i, j) = 0.5 * ((g.node(i + 1, j) - g.node(i, j)).norm() + (g.node(i + 1, j + 1) - g.node(i, j + 1)).norm());
      hj(i, j) = 0.5 * ((g.node(i, j + 1) - g.node(i, j)).norm() + (g.node(i + 1, j + 1) - g.node(i + 1, j)).norm());
      q.max_aspect_ratio = std::max(q.max_aspect_ratio, std::max(wi(i, j) / hj(i, j), hj(i, j) / wi(i, j)));
      const double area = g.CellArea(i, j);
      q.min_area = std::min(q.min_area, area);
      q.total_area += area;
    }
  }
  for (int i = 0; i < g.wake_cells(); ++i) {
    const double r = hj(i, 0) / hj(g.WakeCellPartner(i), 0);
    q.cut_height_ratio = std::max(q.cut_height_ratio, std::max(r, 1.0 / r));
  }
  for (int i = 0; i < ni; ++i) {
    for (int j = 0; j < nj; ++j) {
      if (i + 1 < ni) {
        q.max_stretching_i = std::max(q.max_stretching_i, std::max(wi(i + 1, j) / wi(i, j), wi(i, j) / wi(i + 1, j)));
      }
      if (j + 1 < nj) {
        q.max_stretching_j = std::max(q.max_stretching_j, std::max(hj(i, j + 1) / hj(i, j), hj(i, j) / hj(i, j + 1)));
      }
    }
  }
  return q;
}

StructuredGrid GenerateCGrid(const Naca4& section, const GridOptions& o, GridSummary* summary) {
  o.Validate();
  const auto start = std::chrono::steady_clock::now();
  const int ni = o.ni, nj = o.nj, na = o.airfoil_cells, nw = o.wake_cells();
  const double c = o.chord, radius = o.farfield * c, ds = o.wall_spacing * c;
  StructuredGrid g(ni, nj, nw);

  // 1. Inner boundary.
  std::vector<Eigen::Vector2d> inner(ni + 1), outer(ni + 1);
  const std::vector<Eigen::Vector2d> surface = SurfaceNodes(section, na, c);
  for (int k = 0; k <= na; ++k) inner[nw + k] = surface[k];
  const double te_cell = 0.5 * ((surface[1] - surface[0]).norm() + (surface[na] - surface[na - 1]).norm());
  const std::vector<double> wake = GeometricDistribution(nw, te_cell, radius);
  for (int k = 0; k <= nw; ++k) {
    inner[nw - k] = Eigen::Vector2d(c + wake[k], 0.0);
    inner[ni - nw + k] = Eigen::Vector2d(c + wake[k], 0.0);
  }
  // Front part at the airfoil's arc-length fractions (accumulated from both ends, so that a
  // symmetric section gives a mirror-symmetric mapping).
  std::vector<double> arc(na + 1, 0.0);
  for (int k = 1; k <= na; ++k) arc[k] = arc[k - 1] + (surface[k] - surface[k - 1]).norm();
  const double front = 2.0 * (c - 0.5 * c) + M_PI * radius;
  for (int k = 1; k < na; ++k) {
    const double f = k <= na / 2 ? arc[k] / arc[na] : 1.0 - (arc[na] - arc[k]) / arc[na];
    outer[nw + k] = FrontFarField(f * front, c, radius);
  }
  outer[nw] = Eigen::Vector2d(c, -radius);
  outer[ni - nw] = Eigen::Vector2d(c, radius);
  // Wake part of the far field: geometric from the front part's last spacing to the outflow.
  const std::vector<double> outer_wake = GeometricDistribution(nw, (outer[nw + 1] - outer[nw]).norm(), radius);
  for (int k = 0; k <= nw; ++k) {
    outer[nw - k] = Eigen::Vector2d(c + outer_wake[k], -radius);
    outer[ni - nw + k] = Eigen::Vector2d(c + outer_wake[k], radius);
  }
  // 3. Algebraic grid: straight lines, geometric distribution with the wall spacing first.
  std::vector<std::vector<double>> distance(ni + 1);
  for (int i = 0; i <= ni; ++i) {
    const Eigen::Vector2d d = outer[i] - inner[i];
    distance[i] = GeometricDistribution(nj, ds, d.norm());
    const std::vector<double>& s = distance[i];
    for (int j = 0; j <= nj; ++j) {
      const Eigen::Vector2d p = j == nj ? outer[i] : Eigen::Vector2d(inner[i] + (s[j] / s[nj]) * d);
      g.x(i, j) = p.x();
      g.y(i, j) = p.y();
    }
  }
  GridSummary local;
  GridSummary& sum = summary != nullptr ? *summary : local;
  sum = GridSummary{};
  sum.algebraic = MeasureQuality(g);

  if (o.smoothing_iterations > 0) {
    // Control functions: psi from the algebraic grid at every node (keeps the geometric
    // j-distribution), phi from the inner and outer boundaries blended by the distance fraction
    // along the line (Thomas & Middlecoff 1980), so that the interior's i-spacing is not tied to
    // the skewed straight lines of the algebraic grid.
    Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(ni + 1, nj + 1), psi = phi;
    auto boundary_phi = [&](int i, int j) {
      const Eigen::Vector2d r_xi = 0.5 * (g.node(i + 1, j) - g.node(i - 1, j));
      const Eigen::Vector2d r_xixi = g.node(i + 1, j) - 2.0 * g.node(i, j) + g.node(i - 1, j);
      return std::clamp(-r_xi.dot(r_xixi) / r_xi.squaredNorm(), -1.5, 1.5);
    };
    for (int i = 1; i < ni; ++i) {
      const double phi_inner = boundary_phi(i, 0), phi_outer = boundary_phi(i, nj);
      for (int j = 1; j < nj; ++j) {
        const double w = distance[i][j] / distance[i][nj];
        phi(i, j) = (1.0 - w) * phi_inner + w * phi_outer;
        const Eigen::Vector2d r_eta = 0.5 * (g.node(i, j + 1) - g.node(i, j - 1));
        const Eigen::Vector2d r_etaeta = g.node(i, j + 1) - 2.0 * g.node(i, j) + g.node(i, j - 1);
        psi(i, j) = std::clamp(-r_eta.dot(r_etaeta) / r_eta.squaredNorm(), -1.5, 1.5);
      }
    }
    // Wall normals, smoothed along the C (20 passes of n_i <- n_{i-1} + 2 n_i + n_{i+1},
    // normalised): on a smooth wall this leaves them unchanged to O(h^2), at the trailing-edge
    // corner it spreads the turn of the normal over a few nodes so that the lines do not cross.
    std::vector<Eigen::Vector2d> normal(ni + 1);
    normal[0] = Eigen::Vector2d(0.0, -1.0);
    normal[ni] = Eigen::Vector2d(0.0, 1.0);
    for (int i = 1; i < ni; ++i) {
      const Eigen::Vector2d t = inner[i + 1] - inner[i - 1];
      normal[i] = Eigen::Vector2d(-t.y(), t.x()).normalized();
    }
    for (int pass = 0; pass < 20; ++pass) {
      std::vector<Eigen::Vector2d> next = normal;
      for (int i = 1; i < ni; ++i) next[i] = (normal[i - 1] + 2.0 * normal[i] + normal[i + 1]).normalized();
      normal = next;
    }
    // Weight of the wall-normal line at j (1 at the wall, a Gaussian decay in j). The decay is
    // capped at nj / 3 lines: on coarse grids (nj = 16) a longer normal layer folds the cells
    // at the trailing edge, where the normals of the two surfaces converge.
    std::vector<double> weight(nj + 1, 0.0);
    const double decay = std::min<double>(std::max(1, o.orthogonal_layers), nj / 3.0);
    for (int j = 1; j < nj; ++j) weight[j] = std::exp(-std::pow((j - 1) / decay, 2));
    std::vector<double> ratio(ni + 1, 0.0);
    std::vector<double> arc_j(nj + 1), target(nj + 1);
    std::vector<Eigen::Vector2d> line(nj + 1);
    // Puts the nodes of column i back on the geometric distribution (first step ds) along the
    // column's current polyline, then blends them with the wall-normal line at the same distance.
    auto redistribute = [&](int i) {
      arc_j[0] = 0.0;
      for (int j = 0; j <= nj; ++j) line[j] = g.node(i, j);
      for (int j = 1; j <= nj; ++j) arc_j[j] = arc_j[j - 1] + (line[j] - line[j - 1]).norm();
      ratio[i] = GeometricRatio(nj, arc_j[nj] / ds, ratio[i]);
      double step = ds;
      target[0] = 0.0;
      for (int j = 1; j <= nj; ++j, step *= ratio[i]) target[j] = target[j - 1] + step;
      const double scale = (arc_j[nj] - ds) / (target[nj] - ds);
      int k = 0;
      for (int j = 1; j < nj; ++j) {
        const double t = ds + (target[j] - ds) * scale;
        while (k + 1 < nj && arc_j[k + 1] < t) ++k;
        const double f = std::clamp((t - arc_j[k]) / (arc_j[k + 1] - arc_j[k]), 0.0, 1.0);
        const Eigen::Vector2d on_line = line[k] + f * (line[k + 1] - line[k]);
        const Eigen::Vector2d p = weight[j] * (inner[i] + t * normal[i]) + (1.0 - weight[j]) * on_line;
        g.x(i, j) = p.x();
        g.y(i, j) = p.y();
      }
    };
    for (int i = 1; i < ni; ++i) redistribute(i);
    std::vector<int> order;
    for (int k = 1; k < ni / 2; ++k) {
      order.push_back(k);
      order.push_back(ni - k);
    }
    order.push_back(ni / 2);
    sum.status = GridSummary::Status::kNoConvergence;
    Eigen::MatrixXd x_old, y_old;
    for (int it = 1; it <= o.smoothing_iterations; ++it) {
      x_old = g.xs();
      y_old = g.ys();
      // Alternating directions: implicit along j (the stiff direction near the wall), then i.
      Sweep(g, phi, psi, o.relaxation, order, true, 1);
      Sweep(g, phi, psi, o.relaxation, order, false, 1);
      for (int i : order) redistribute(i);
      double update = 0.0;
      for (int i = 1; i < ni; ++i) {
        for (int j = 1; j < nj; ++j) {
          const double size = std::hypot(g.x(i, j) - g.x(i, j - 1), g.y(i, j) - g.y(i, j - 1));
          const double du = std::hypot(g.x(i, j) - x_old(i, j), g.y(i, j) - y_old(i, j)) / size;
          update = std::isfinite(du) ? std::max(update, du) : du;  // std::max would hide a NaN.
          if (!std::isfinite(update)) break;
        }
        if (!std::isfinite(update)) break;
      }
      if (it == 1) sum.initial_update = update;
      sum.final_update = update;
      sum.iterations = it;
      if (!std::isfinite(update)) {
        sum.status = GridSummary::Status::kDiverged;
        break;
      }
      if (update < o.smoothing_tolerance) {
        sum.status = GridSummary::Status::kConverged;
        break;
      }
    }
    sum.message = fmt::format("elliptic smoothing {} after {} sweeps (max relative update {:.3g} -> {:.3g}, tolerance {:.3g})",
                              sum.status == GridSummary::Status::kConverged   ? "converged"
                              : sum.status == GridSummary::Status::kDiverged ? "diverged"
                                                                             : "did not converge",
                              sum.iterations, sum.initial_update, sum.final_update, o.smoothing_tolerance);
    // 5. Fold repair (grid.h): where the smoothing folded cells (e.g. the wall-normal blend at the
    // trailing edge with a coarse wall spacing), relax the nodes near them without the blend. A
    // grid that stays folded is returned as is (its min_area says so).
    const std::vector<std::pair<int, int>> folded = FoldedCells(g);
    if (!folded.empty()) {
      sum.folded_cells = static_cast<int>(folded.size());
      sum.folded_min_area = MinArea(g);
      int i0 = ni, i1 = 0, j0 = nj, j1 = 0;
      for (const auto& [i, j] : folded) {
        i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
      }
      const std::string where = fmt::format("{} cells in i {}..{}, j {}..{}, min area {:.3g} m^2", folded.size(),
                                            i0, i1, j0, j1, sum.folded_min_area);
      if (sum.status == GridSummary::Status::kDiverged) {
        sum.message += fmt::format("; folded: {}", where);  // NaN: no repair of a blown-up grid.
      } else {
        const auto [radius, moved] = RepairFolds(g, phi, psi, folded, o.smoothing_tolerance);
        sum.repair_radius = radius;
        sum.repaired_nodes = moved;
        sum.message += radius > 0
                           ? fmt::format("; the smoothing folded {}: repaired by relaxing the {} nodes within {} "
                                         "of them without the wall-normal blend, min area now {:.3g} m^2",
                                         where, moved, radius, MinArea(g))
                           : fmt::format("; folded: {}, not repairable (relaxing the nodes within 32 of them "
                                         "without the wall-normal blend does not unfold them)",
                                         where);
      }
    }
  } else {
    sum.message = "algebraic grid (no smoothing requested)";
  }
  sum.smoothed = MeasureQuality(g);
  sum.message += fmt::format("; wake-cut cell-height ratio {:.4f}", sum.smoothed.cut_height_ratio);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

}  // namespace lcokit::cfd
