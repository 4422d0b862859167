// Hand-built ROM files for the tests of the ROM in use (aero.model = rom:FILE): the Jones-Wagner
// Theodorsen model written exactly in the ROM's form (aero/rom_model.h), and a nonlinear variant,
// so that tests do not depend on a fitted model.
//
// Theodorsen with R. T. Jones's Wagner states (aero/theodorsen.h) in reduced form: with the
// three-quarter-chord downwash angle w = alpha + h'/U + (1/2 - a) b alpha'/U and xi_i the lag of w
// with pole eps_i (d xi_i/ds = eps_i (w - xi_i)),
//   CL = L0 / (rho U^2 b span) = 2 pi [(1 - psi1 - psi2) w + sum_i psi_i xi_i] + pi b alpha'/U,
//   CM = M0 / (2 rho U^2 b^2 span) = pi (a + 1/2) [same bracket] - (pi/2) (1/2 - a) b alpha'/U,
// the last terms Theodorsen's non-circulatory rate terms (the added mass is the ROM's own,
// potential flow). Over the ROM inputs u = (alpha, h'/U, b alpha'/U), w = (1, 1, 1/2 - a) . u and
// the lag of w is the same combination of the per-input lags, so
//   D   = [2 pi (1 - psi1 - psi2) (1, 1, 1/2 - a) + (0, 0, pi);
//          pi (a + 1/2) (1 - psi1 - psi2) (1, 1, 1/2 - a) - (0, 0, (pi/2)(1/2 - a))],
//   C_i = [2 pi psi_i (1, 1, 1/2 - a);  pi (a + 1/2) psi_i (1, 1, 1/2 - a)],  lambda_i = eps_i,
// in format 1's form (a lag per input); aero::ConvertFormat1 folds the pitch-rate lag into D and
// C_i's first column, so that the tests also hold that map exact.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "lcokit/aero/rom_model.h"
#include "lcokit/aero/theodorsen.h"

namespace lcokit::testing {

// An envelope no test run leaves.
inline aero::RomEnvelope WideEnvelope() {
  aero::RomEnvelope e;
  e.max_alpha = 1.0;
  e.max_plunge = 100.0;
  e.k_min = 0.0;
  e.k_max = 100.0;
  e.velocity_min = 0.0;
  e.velocity_max = 1e4;
  e.reynolds_min = 0.0;
  e.reynolds_max = 1e9;
  return e;
}

// Exactly JonesWagnerTheodorsen with lift slope 2 pi, about the elastic axis a.
inline aero::RomFile JonesWagnerRom(double elastic_axis, double semichord = 0.1064) {
  const double a = elastic_axis;
  aero::RomFile rom;
  aero::RomParameters& p = rom.parameters;
  p.structure = aero::RomStructure::kLinear;
  p.lambda = {aero::kJonesEps1, aero::kJonesEps2};
  const double psi[2] = {aero::kJonesPsi1, aero::kJonesPsi2};
  const Eigen::RowVector3d w(1.0, 1.0, 0.5 - a);
  const double cl_w = 2.0 * M_PI, cm_w = M_PI * (a + 0.5);
  const double direct = 1.0 - psi[0] - psi[1];
  p.d.row(0) = cl_w * direct * w + Eigen::RowVector3d(0.0, 0.0, M_PI);
  p.d.row(1) = cm_w * direct * w - Eigen::RowVector3d(0.0, 0.0, 0.5 * M_PI * (0.5 - a));
  for (int i = 0; i < 2; ++i) {
    Eigen::Matrix<double, 2, 3> c;
    c.row(0) = cl_w * psi[i] * w;
    c.row(1) = cm_w * psi[i] * w;
    p.c.push_back(c);
  }
  p.cl_poly.assign(aero::kRomPowers.size(), 0.0);
  p.cm_poly.assign(aero::kRomPowers.size(), 0.0);
  p.cl_used.assign(aero::kRomPowers.size(), false);
  p.cm_used.assign(aero::kRomPowers.size(), false);
  p = aero::ConvertFormat1(p);
  rom.section.semichord = semichord;
  rom.section.elastic_axis = a;
  rom.section.flow_model = "theodorsen";
  rom.envelope = WideEnvelope();
  rom.datasets = nlohmann::json::array();
  rom.metrics = nlohmann::json::object();
  return rom;
}

// The same with separation lags (lambda_phi = 0.2 of CL, lambda_phi_cm = 0.35 of CM) and odd
// terms: CL -4 phi_cl^3, CM +0.8 phi_cm^3 -6 phi_cm^5 (lift falling off with the lagged angle; a
// nonzero phi^5 term in the moment).
inline aero::RomFile NonlinearRom(double elastic_axis, double semichord = 0.1064) {
  aero::RomFile rom = JonesWagnerRom(elastic_axis, semichord);
  aero::RomParameters& p = rom.parameters;
  p.structure = aero::RomStructure::kNonlinear;
  p.lambda_phi = 0.2;
  p.lambda_phi_cm = 0.35;
  p.cl_poly = {-4.0, 0.0};
  p.cl_used = {true, false};
  p.cm_poly = {0.8, -6.0};
  p.cm_used = {true, true};
  return rom;
}

}  // namespace lcokit::testing
