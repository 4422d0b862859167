// Diagnostic driver of the Euler study on 600 x 80 (RESULTS.md section 7; not part of lcokit):
// NACA 0015 Euler on the C-grid of GridOptions (chord 1), stage 1 = FlowSolver::SolveSteady as
// `lco cfd polar` runs it (CFL 5 ramped to 50, the stall control) with limiter LIM1 for IT1
// iterations from the free stream, then stage 2 = the unlimited scheme from stage 1's state,
// IT2 iterations of FlowSolver::Iterate at the fixed CFL CFL2 (no ramp, no stall control),
// printing every 100 iterations the residual (sum of the three RMS), its drop as SolveSteady
// measures it (max over equations of RMS / the largest of stage 1's first 5 iterations), the
// loads, and every 500 the three cells with the largest |R| / V. Stops when the drop is below
// 1e-6 and CL changed less than 1e-5 over 50 iterations (SolveSteady's criterion, CL only).
// Writes the final flow to VTK if a path is given.
//
// Build (from the repository root, after the library is built in build/):
//   g++ -O2 -std=c++20 -fopenmp -Iinclude -I/usr/include/eigen3 \
//     studies/cfd-validation/euler_diagnosis.cc build/liblcokit_cfd.a build/liblcokit_core.a \
//     -lfmt -o /tmp/euler_diagnosis
// Run: OMP_NUM_THREADS=1 /tmp/euler_diagnosis NI NJ AIRFOIL_CELLS WALL_SPACING ALPHA LIM1 IT1 IT2 CFL2 [VTK]
//   LIM1: none | vanalbada | minmod | vanleer.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <cmath>
#include <algorithm>
#include <vector>
#include <array>
#include "lcokit/cfd/grid.h"
#include "lcokit/cfd/naca.h"
#include "lcokit/cfd/solver.h"
#include "lcokit/cfd/flow_io.h"
#include <fstream>
using namespace lcokit::cfd;
Limiter Lim(const std::string& s) {
  if (s == "vanalbada") return Limiter::kVanAlbada;
  if (s == "minmod") return Limiter::kMinmod;
  if (s == "vanleer") return Limiter::kVanLeer;
  return Limiter::kNone;
}
void Worst(FlowSolver& s, int k) {
  Eigen::MatrixXd r = s.Residual();
  struct C { double v; int i, j; };
  std::vector<C> cs;
  for (int j = 0; j < s.nj(); ++j)
    for (int i = 0; i < s.ni(); ++i) {
      const int row = i + s.ni() * j;
      cs.push_back({r.row(row).norm() / s.CellVolume(i, j), i, j});
    }
  std::partial_sort(cs.begin(), cs.begin() + k, cs.end(), [](auto& a, auto& b) { return a.v > b.v; });
  for (int n = 0; n < k; ++n) {
    auto x = s.CellCentre(cs[n].i, cs[n].j);
    std::printf("    worst |R|/V %.3e at (%d,%d) x %.4f y %.4f\n", cs[n].v, cs[n].i, cs[n].j, x.x(), x.y());
  }
}
int main(int argc, char** argv) {
  setvbuf(stdout, nullptr, _IOLBF, 0);
  if (argc < 10) { std::printf("ni nj na ws alpha lim1 it1 it2 cfl2 [vtk]\n"); return 2; }
  GridOptions go; go.ni = atoi(argv[1]); go.nj = atoi(argv[2]); go.airfoil_cells = atoi(argv[3]);
  go.wall_spacing = atof(argv[4]); go.chord = 1.0;
  const double alpha = atof(argv[5]);
  const std::string lim1 = argv[6];
  const int it1 = atoi(argv[7]), it2 = atoi(argv[8]);
  const double cfl2 = atof(argv[9]);
  StructuredGrid g = GenerateCGrid(Naca4::Parse("0015"), go);
  FlowConditions fc; fc.alpha_deg = alpha; fc.reynolds = 2.5536e5; fc.moment_reference = {0.3, 0.0};
  SolverOptions so; so.model = TurbulenceModel::kEuler; so.threads = 1; so.cfl_max = 50;
  so.cfl_start = 5; so.max_iterations = it1;
  so.muscl.limiter = Lim(lim1);
  FlowSolver s1(g, 1.0, fc, so);
  s1.InitialiseFreeStream();
  SteadySummary r1 = s1.SolveSteady();
  std::printf("stage 1 (%s): %s\n  CL %.6f CD %.6f CM %.6f\n", lim1.c_str(), r1.message.c_str(), r1.loads.cl, r1.loads.cd, r1.loads.cm);
  Worst(s1, 3);
  so.muscl.limiter = Limiter::kNone;
  so.max_iterations = it2;
  FlowSolver s2(g, 1.0, fc, so);
  s2.CopyStateFrom(s1);
  double ref = 0;
  std::array<double, 3> r5{0, 0, 0};  // The solver's reference: max of the first 5 iterations.
  for (int k = 0; k < 5 && k < (int)r1.history.size(); ++k)
    for (int e = 0; e < 3; ++e) r5[e] = std::max(r5[e], r1.history[k].residual[e]);
  std::vector<double> cls;
  for (int it = 1; it <= it2; ++it) {
    IterationRecord rec = s2.Iterate(cfl2);
    double tot = rec.residual[0] + rec.residual[1] + rec.residual[2];
    double drop = 0;
    for (int e = 0; e < 3; ++e) drop = std::max(drop, rec.residual[e] / r5[e]);
    cls.push_back(rec.cl);
    if (it == 1) ref = tot;
    bool steady = it > 50 && std::abs(cls.back() - cls[cls.size() - 51]) < 1e-5;
    if (it % 100 == 0 || it == 1) {
      std::printf("  it %d res %.3e (%.2e of first) drop %.2e CL %.6f CD %.6f CM %.6f\n", it, tot, tot / ref, drop, rec.cl, rec.cd, rec.cm);
      if (it % 500 == 0 || it == 1) Worst(s2, 3);
    }
    if (drop < 1e-6 && steady) {
      std::printf("  CONVERGED at stage-2 iteration %d: drop %.2e CL %.6f CD %.6f CM %.6f\n", it, drop, rec.cl, rec.cd, rec.cm);
      Worst(s2, 3);
      break;
    }
    if (!std::isfinite(tot)) break;
  }
  if (argc > 10) { std::ofstream f(argv[10]); WriteFlowVtk(f, s2, 1.0); }
  return 0;
}
