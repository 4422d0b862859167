// C-grid generator: positivity, conservation of area, symmetry, wake cut, wall spacing and
// orthogonality, option validation.
#include "lcokit/cfd/grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lcokit/cfd/grid_io.h"
#include "lcokit/core/error.h"

namespace lcokit::cfd {
namespace {

// The seed grid (300 x 40, 200 on the airfoil, 10 chords), generated once (~0.3 s).
const StructuredGrid& SeedGrid(GridSummary* summary = nullptr) {
  static GridSummary s;
  static const StructuredGrid g = GenerateCGrid(Naca4::Parse("0015"), GridOptions{}, &s);
  if (summary != nullptr) *summary = s;
  return g;
}

double PolygonArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& u = p[k];
    const auto& v = p[(k + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

TEST(GeometricDistribution, FirstStepAndTotalExact) {
  const auto s = GeometricDistribution(40, 1e-4, 9.5);
  EXPECT_NEAR(s[1], 1e-4, 1e-18);
  EXPECT_EQ(s[40], 9.5);
  const double q = (s[2] - s[1]) / s[1];
  for (int k = 2; k < 40; ++k) EXPECT_NEAR((s[k + 1] - s[k]) / (s[k] - s[k - 1]), q, 1e-9 * q);
}

TEST(CGrid, SeedGridCellsPositiveAndConverged) {
  GridSummary sum;
  const StructuredGrid& g = SeedGrid(&sum);
  EXPECT_EQ(sum.status, GridSummary::Status::kConverged) << sum.message;
  for (int i = 0; i < g.ni(); ++i) {
    for (int j = 0; j < g.nj(); ++j) ASSERT_GT(g.CellArea(i, j), 0.0) << i << " " << j;
  }
  EXPECT_GT(sum.smoothed.min_area, 0.0);
}

TEST(CGrid, AreaSumEqualsDomainArea) {
  // Shoelace over the outer loop (far field at j = nj, closed through the outflow lines) minus
  // the airfoil polygon: the cell areas telescope to it exactly, so round-off only (1e-12
  // relative on ~367 chords^2).
  const StructuredGrid& g = SeedGrid();
  std::vector<Eigen::Vector2d> outer, airfoil;
  for (int i = 0; i <= g.ni(); ++i) outer.push_back(g.node(i, g.nj()));
  for (int j = g.nj() - 1; j >= 0; --j) outer.push_back(g.node(g.ni(), j));
  for (int j = 1; j < g.nj(); ++j) outer.push_back(g.node(0, j));
  for (int i = g.trailing_edge_lower(); i < g.trailing_edge_upper(); ++i) airfoil.push_back(g.node(i, 0));
  double sum = 0.0;
  for (int i = 0; i < g.ni(); ++i) {
    for (int j = 0; j < g.nj(); ++j) sum += g.CellArea(i, j);
  }
  // Both loops run clockwise (i along the C goes clockwise around the airfoil).
  const double domain = std::abs(PolygonArea(outer)) - std::abs(PolygonArea(airfoil));
  EXPECT_NEAR(sum, domain, 1e-12 * domain);
  // The airfoil polygon is the section: area 0.68085 t c^2 (integral of 2 y_t), to the polygon
  // error of 200 cosine-clustered cells (1.1e-4 relative measured; bound 5e-4).
  EXPECT_NEAR(std::abs(PolygonArea(airfoil)), 0.68085 * 0.15, 5e-4 * 0.68085 * 0.15);
}

TEST(CGrid, SymmetricSectionGivesSymmetricGrid) {
  // y(i, j) = -y(ni - i, j), x(i, j) = x(ni - i, j): the construction and the sweep order are
  // mirror-symmetric, so round-off only (1e-12 on coordinates up to 11 chords).
  const StructuredGrid& g = SeedGrid();
  double worst = 0.0;
  for (int i = 0; i <= g.ni(); ++i) {
    for (int j = 0; j <= g.nj(); ++j) {
      worst = std::max(worst, std::abs(g.y(i, j) + g.y(g.ni() - i, j)));
      worst = std::max(worst, std::abs(g.x(i, j) - g.x(g.ni() - i, j)));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(CGrid, WakeCutNodesCoincide) {
  const StructuredGrid& g = SeedGrid();
  ASSERT_EQ(g.wake_cells(), 50);
  for (int i = 0; i <= g.wake_cells(); ++i) {
    EXPECT_EQ(g.x(i, 0), g.x(g.WakeNodePartner(i), 0)) << i;
    EXPECT_EQ(g.y(i, 0), g.y(g.WakeNodePartner(i), 0)) << i;
    EXPECT_EQ(g.y(i, 0), 0.0);
  }
  EXPECT_TRUE(g.IsWakeCutFace(0));
  EXPECT_TRUE(g.IsWakeCutFace(g.ni() - 1));
  EXPECT_FALSE(g.IsWakeCutFace(g.wake_cells()));
  EXPECT_EQ(g.WakeCellPartner(0), g.ni() - 1);
  // The faces across the cut are the same segment with opposite normals.
  for (int i = 0; i < g.wake_cells(); ++i) {
    const Eigen::Vector2d a = g.JFaceNormal(i, 0), b = g.JFaceNormal(g.WakeCellPartner(i), 0);
    EXPECT_NEAR((a + b).norm(), 0.0, 1e-15) << i;
  }
}

TEST(CGrid, WallSpacingAndOrthogonality) {
  GridSummary sum;
  const StructuredGrid& g = SeedGrid(&sum);
  // First spacing = the requested 1e-4 chords (the wall-normal weight is 1 at j = 1: exact to
  // round-off).
  for (int i = g.trailing_edge_lower(); i <= g.trailing_edge_upper(); ++i) {
    EXPECT_NEAR((g.node(i, 1) - g.node(i, 0)).norm(), 1e-4, 1e-15) << i;
  }
  // Orthogonality at the wall and at the first interior line: below 5 deg (the worst is at the
  // trailing-edge corner, whose normal is smoothed over a few nodes), far better than the
  // algebraic grid's straight lines (> 30 deg near the leading edge).
  EXPECT_LT(sum.smoothed.wall_orthogonality, 5.0);
  EXPECT_LT(sum.smoothed.first_line_orthogonality, 5.0);
  EXPECT_GT(sum.algebraic.wall_orthogonality, 30.0);
}

TEST(CGrid, RefinedWallGridPositive) {
  // y+ ~ 0.25 at Re 2.6e5: 2e-5 chords with 64 cells normal; a short smoothing budget (the cells
  // must be positive whatever state the smoothing stops in).
  GridOptions o;
  o.nj = 64;
  o.wall_spacing = 2e-5;
  o.smoothing_iterations = 200;
  GridSummary sum;
  const StructuredGrid g = GenerateCGrid(Naca4::Parse("0012"), o, &sum);
  EXPECT_GT(sum.smoothed.min_area, 0.0);
  EXPECT_NEAR(sum.smoothed.wall_spacing_min, 2e-5, 1e-15);
  EXPECT_NEAR(sum.smoothed.wall_spacing_max, 2e-5, 1e-15);
}

// NACA 2412 (cambered: the two sides of the C differ) with the seed options, generated once.
const StructuredGrid& CamberedGrid(GridSummary* summary = nullptr) {
  static GridSummary s;
  static const StructuredGrid g = GenerateCGrid(Naca4::Parse("2412"), GridOptions{}, &s);
  if (summary != nullptr) *summary = s;
  return g;
}

TEST(CGrid, JStretchingIsTheGeometricRatio) {
  // The algebraic grid's j-distribution is geometric with q = 1.294 (40 cells, 1e-4 to ~10
  // chords). The smoothed grid keeps it along every j-line: the measured ratio uses cell
  // heights averaged over two neighbouring columns whose lengths differ slightly (1.297
  // measured), so 1.30 bounds it; the fixed near-wall layer of the old generator gave 15 at the
  // leading edge (j = 9 -> 10).
  for (const bool cambered : {false, true}) {
    GridSummary sum;
    cambered ? CamberedGrid(&sum) : SeedGrid(&sum);
    EXPECT_EQ(sum.status, GridSummary::Status::kConverged) << sum.message;
    EXPECT_NEAR(sum.algebraic.max_stretching_j, 1.294, 1e-3) << cambered;
    EXPECT_LT(sum.smoothed.max_stretching_j, 1.30) << cambered;
    EXPECT_GT(sum.smoothed.min_area, 0.0) << cambered;
    // Orthogonality within 5 deg at the wall and the first line (4.6 / 4.7 deg measured for
    // 2412, at the trailing-edge corner).
    EXPECT_LT(sum.smoothed.wall_orthogonality, 5.0) << cambered;
    EXPECT_LT(sum.smoothed.first_line_orthogonality, 5.0) << cambered;
  }
}

TEST(CGrid, SkewBounded) {
  // Max deviation of the i/j line angle from 90 deg: 47 (0015) and 51 (2412) deg measured, in
  // the far field behind the trailing edge where the cosine-clustered j-lines fan out; 60 deg
  // is the bound a finite-volume solver tolerates. Next to the outflow lines (i = 1, ni - 1) the
  // grid is nearly Cartesian: 3.3 deg measured, bound 10.
  for (const bool cambered : {false, true}) {
    GridSummary sum;
    const StructuredGrid& g = cambered ? CamberedGrid(&sum) : SeedGrid(&sum);
    EXPECT_LT(sum.smoothed.max_skew, 60.0) << cambered;
    for (int i : {1, g.ni() - 1}) {
      for (int j = 1; j < g.nj(); ++j) {
        const Eigen::Vector2d a = g.node(i + 1, j) - g.node(i - 1, j), b = g.node(i, j + 1) - g.node(i, j - 1);
        const double deviation = std::asin(std::abs(a.dot(b)) / (a.norm() * b.norm())) * 180.0 / M_PI;
        EXPECT_LT(deviation, 10.0) << cambered << " " << i << " " << j;
      }
    }
  }
}

TEST(CGrid, WakeCutCellHeightsMatch) {
  // The first cells on both sides of the cut have the wall spacing as height (both columns are
  // put on the same geometric distribution, along normals (0, -/+1)): ratio 1 to round-off
  // (4.5e-14 measured for 2412, whose two sides differ; bound 1e-9).
  for (const bool cambered : {false, true}) {
    GridSummary sum;
    cambered ? CamberedGrid(&sum) : SeedGrid(&sum);
    EXPECT_NEAR(sum.smoothed.cut_height_ratio, 1.0, 1e-9) << cambered;
  }
  // The metric sees a mismatch: doubling the height of the last upper-side wake cell gives 2.
  StructuredGrid g = SeedGrid();
  const int ni = g.ni();
  for (int i : {ni - 1, ni}) g.y(i, 1) = 2.0 * g.y(i, 1);
  EXPECT_NEAR(MeasureQuality(g).cut_height_ratio, 2.0, 1e-9);
}

TEST(CGrid, DivergenceIsReported) {
  // Over-relaxation 1.8 blows the seed grid up (NaN): a status, not "converged".
  GridOptions o;
  o.relaxation = 1.8;
  o.smoothing_iterations = 300;
  GridSummary sum;
  GenerateCGrid(Naca4::Parse("0015"), o, &sum);
  EXPECT_NE(sum.status, GridSummary::Status::kConverged) << sum.message;
}

TEST(CGrid, CoarseGridPositive) {
  // 100 x 16 (geometric ratio 2.07): a near-wall normal layer as long as the seed grid's folds
  // the trailing-edge cells; its decay is capped at nj / 3 lines.
  GridOptions o;
  o.ni = 100, o.nj = 16, o.airfoil_cells = 60;
  GridSummary sum;
  GenerateCGrid(Naca4::Parse("0015"), o, &sum);
  EXPECT_GT(sum.smoothed.min_area, 0.0) << sum.message;
}

TEST(CGrid, CoarseWallSpacingFoldIsRepaired) {
  // Seed grid with the wall spacing 1e-3 chords: the elliptic smoothing folds 32 cells at the
  // trailing edge (i 49-50 and 249-250, j 8-15; min area -2.4e-8 m^2 at the NATA chord) while
  // the algebraic grid is valid; the fold repair relaxes the nodes near them without the
  // wall-normal blend. Before the repair existed this grid came out folded (solver problem 12
  // of studies/cfd-validation/RESULTS.md).
  GridOptions o;
  o.wall_spacing = 1e-3;
  GridSummary sum;
  const StructuredGrid g = GenerateCGrid(Naca4::Parse("0015"), o, &sum);
  EXPECT_GT(sum.algebraic.min_area, 0.0);
  EXPECT_GT(sum.folded_cells, 0) << sum.message;  // The smoothing did fold: the case is live.
  EXPECT_LT(sum.folded_min_area, 0.0);
  EXPECT_GT(sum.repair_radius, 0) << sum.message;
  EXPECT_GT(sum.smoothed.min_area, 0.0) << sum.message;
  for (int i = 0; i < g.ni(); ++i) {
    for (int j = 0; j < g.nj(); ++j) ASSERT_GT(g.CellArea(i, j), 0.0) << i << " " << j;
  }
  EXPECT_NE(sum.message.find("repaired by relaxing"), std::string::npos) << sum.message;
  // Local: the wall spacing and the wall orthogonality of the smoothed grid are kept (the
  // algebraic grid's orthogonality is 67 deg), only nodes near the fold move, and the repaired
  // grid is still mirror-symmetric.
  EXPECT_LT(sum.repaired_nodes, 1000);
  EXPECT_NEAR(sum.smoothed.wall_spacing_min, 1e-3, 1e-9);
  EXPECT_NEAR(sum.smoothed.wall_spacing_max, 1e-3, 1e-9);
  EXPECT_LT(sum.smoothed.wall_orthogonality, 5.0);
  double worst = 0.0;
  for (int i = 0; i <= g.ni(); ++i) {
    for (int j = 0; j <= g.nj(); ++j) {
      worst = std::max({worst, std::abs(g.y(i, j) + g.y(g.ni() - i, j)), std::abs(g.x(i, j) - g.x(g.ni() - i, j))});
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(CGrid, SeedGridNeedsNoRepair) {
  GridSummary sum;
  SeedGrid(&sum);
  EXPECT_EQ(sum.folded_cells, 0);
  EXPECT_EQ(sum.repair_radius, 0);
}

TEST(CGrid, SelfIntersectingSectionStaysFolded) {
  // NACA 9199 (99 % thick, 9 % camber at 10 % chord): the section's own outline crosses itself
  // near the leading edge; the algebraic grid is folded too, and the repair does not unfold the
  // smoothed one: the grid is returned folded (callers reject it).
  GridSummary sum;
  GenerateCGrid(Naca4::Parse("9199"), GridOptions{}, &sum);
  EXPECT_LE(sum.algebraic.min_area, 0.0);
  EXPECT_GT(sum.folded_cells, 0);
  EXPECT_EQ(sum.repair_radius, 0);
  EXPECT_LE(sum.smoothed.min_area, 0.0) << sum.message;
  EXPECT_NE(sum.message.find("not repairable"), std::string::npos) << sum.message;
}

TEST(CGrid, CellsAreClosed) {
  // Sum of the outward face normals of every cell is zero (round-off, 1e-15 m).
  const StructuredGrid& g = SeedGrid();
  for (int i = 0; i < g.ni(); i += 7) {
    for (int j = 0; j < g.nj(); j += 3) {
      const Eigen::Vector2d s = g.IFaceNormal(i + 1, j) - g.IFaceNormal(i, j) + g.JFaceNormal(i, j + 1) -
                                g.JFaceNormal(i, j);
      EXPECT_NEAR(s.norm(), 0.0, 1e-13) << i << " " << j;
    }
  }
}

TEST(GridOptions, BadOptionsNameTheField) {
  auto field = [](GridOptions o) -> std::string {
    try {
      o.Validate();
    } catch (const InputError& e) {
      return e.where();
    }
    return "";
  };
  GridOptions o;
  EXPECT_EQ(field(o), "");
  o.nj = 3;
  EXPECT_EQ(field(o), "nj");
  o = {};
  o.airfoil_cells = 302;
  EXPECT_EQ(field(o), "airfoil_cells");
  o = {};
  o.farfield = 1.0;
  EXPECT_EQ(field(o), "farfield");
  o = {};
  o.wall_spacing = NAN;
  EXPECT_EQ(field(o), "wall_spacing");
  o.wall_spacing = 0.0;
  EXPECT_EQ(field(o), "wall_spacing");
}

TEST(GridIo, Plot3dHeaderAndCount) {
  GridOptions o;
  o.ni = 20, o.nj = 4, o.airfoil_cells = 12, o.smoothing_iterations = 5;
  const StructuredGrid g = GenerateCGrid(Naca4::Parse("0015"), o);
  std::ostringstream os;
  WritePlot3d(os, g);
  std::istringstream in(os.str());
  int ni = 0, nj = 0;
  in >> ni >> nj;
  EXPECT_EQ(ni, 21);
  EXPECT_EQ(nj, 5);
  std::vector<double> v;
  for (double d; in >> d;) v.push_back(d);
  ASSERT_EQ(v.size(), 2u * 21 * 5);
  EXPECT_EQ(v[3 + 21 * 2], g.x(3, 2));
  EXPECT_EQ(v[21 * 5 + 3 + 21 * 2], g.y(3, 2));
}

}  // namespace
}  // namespace lcokit::cfd
