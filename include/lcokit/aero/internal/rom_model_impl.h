// Templates of aero/rom_model.h.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace lcokit::aero {
namespace internal {

// The exact one-step map of d x / ds = lambda (u - x) over a step ds, for u the cubic Hermite
// interpolant of (u0, u0', u1, u1'): x1 = e x0 + w00 u0 + w10 ds u0' + w01 u1 + w11 ds u1'.
// The kernel integral is a composite 6-point Gauss-Legendre rule (sub-intervals of mu = lambda ds
// at most 1.5: below 1e-11 of the step's forcing).
template <typename T>
struct LagStep {
  T e, w00, w10, w01, w11;
};

template <typename T>
LagStep<T> MakeLagStep(const T& lambda, double ds) {
  using std::ceil;
  using std::exp;
  static constexpr double kX[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                                   0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
  static constexpr double kW[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                                   0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  const T mu = lambda * ds;
  double mu_value;
  if constexpr (std::is_same_v<T, double>) {
    mu_value = mu;
  } else {
    mu_value = mu.a;
  }
  const int parts = std::max(1, static_cast<int>(std::ceil(mu_value / 1.5)));
  LagStep<T> s;
  s.e = exp(-mu);
  s.w00 = s.w10 = s.w01 = s.w11 = T(0.0);
  for (int p = 0; p < parts; ++p) {
    for (int q = 0; q < 6; ++q) {
      const double tau = (p + 0.5 * (kX[q] + 1.0)) / parts;
      const double g = 0.5 * kW[q] / parts;
      const T kernel = mu * exp(-mu * (1.0 - tau)) * g;
      const double t2 = tau * tau, t3 = t2 * tau;
      s.w00 += kernel * (2.0 * t3 - 3.0 * t2 + 1.0);
      s.w10 += kernel * ((t3 - 2.0 * t2 + tau) * ds);
      s.w01 += kernel * (-2.0 * t3 + 3.0 * t2);
      s.w11 += kernel * ((t3 - t2) * ds);
    }
  }
  return s;
}

}  // namespace internal

template <typename T>
void SimulateReduced(const std::vector<T>& lambda, const std::vector<Eigen::Matrix<T, 2, 3>>& c,
                     const Eigen::Matrix<T, 2, 3>& d, bool nonlinear, const T& lambda_phi,
                     const T& lambda_phi_cm, const std::vector<T>& cl_poly, const std::vector<T>& cm_poly,
                     double elastic_axis, const ReducedRecord& r, std::vector<T>* cl,
                     std::vector<T>* cm) {
  const std::size_t n = r.u.size();
  const int order = static_cast<int>(lambda.size());
  cl->assign(n, T(0.0));
  cm->assign(n, T(0.0));
  if (n == 0) return;
  std::vector<internal::LagStep<T>> steps;
  for (int i = 0; i < order; ++i) steps.push_back(internal::MakeLagStep(lambda[i], r.ds));
  internal::LagStep<T> phi_step{}, phim_step{};
  if (nonlinear) phi_step = internal::MakeLagStep(lambda_phi, r.ds), phim_step = internal::MakeLagStep(lambda_phi_cm, r.ds);
  const double wa = 0.5 - elastic_axis;
  auto downwash = [&](const Eigen::Vector3d& u) { return u[0] + u[1] + wa * u[2]; };
  // Steady state at the first sample.
  std::vector<Eigen::Matrix<T, 3, 1>> xi(order);
  for (int i = 0; i < order; ++i) {
    xi[i] = r.u[0].cast<T>();
    xi[i][2] = T(0.0);  // No pitch-rate lag (C_i's third column is zero).
  }
  T phi = T(downwash(r.u[0])), phim = phi;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const Eigen::Vector3d& u0 = r.u[k - 1];
      const Eigen::Vector3d& u1 = r.u[k];
      const Eigen::Vector3d& du0 = r.du[k - 1];
      const Eigen::Vector3d& du1 = r.du[k];
      for (int i = 0; i < order; ++i) {
        const internal::LagStep<T>& s = steps[i];
        for (int j = 0; j < kRomLagInputs; ++j)
          xi[i][j] = s.e * xi[i][j] + s.w00 * u0[j] + s.w10 * du0[j] + s.w01 * u1[j] + s.w11 * du1[j];
      }
      if (nonlinear) {
        const double w0 = downwash(u0), w0s = downwash(du0), w1 = downwash(u1), w1s = downwash(du1);
        const internal::LagStep<T>& s = phi_step;
        phi = s.e * phi + s.w00 * w0 + s.w10 * w0s + s.w01 * w1 + s.w11 * w1s;
        const internal::LagStep<T>& m = phim_step;
        phim = m.e * phim + m.w00 * w0 + m.w10 * w0s + m.w01 * w1 + m.w11 * w1s;
      }
    }
    Eigen::Matrix<T, 2, 1> y = d * r.u[k].cast<T>();
    for (int i = 0; i < order; ++i) y += c[i] * xi[i];
    if (nonlinear) {
      for (std::size_t p = 0; p < kRomPowers.size(); ++p) {
        T power = phi, power_m = phim;
        for (int e = 1; e < kRomPowers[p]; ++e) power *= phi, power_m *= phim;
        y[0] += cl_poly[p] * power;
        y[1] += cm_poly[p] * power_m;
      }
    }
    (*cl)[k] = y[0];
    (*cm)[k] = y[1];
  }
}

template <typename T>
void RomAeroModel::Compute(const T* z, T* out) const {
  const double b = s_.semichord, a = s_.elastic_axis;
  const T& hdot = z[2];
  const T& alpha = z[1];
  const T& alphadot = z[3];
  const T& u = z[4];
  const T* x = z + 5;
  const int order = p_.order();
  // U^2 CL and U^2 CM, regular at U = 0.
  T cl2 = u * u * (p_.d(0, 0) * alpha) + u * (p_.d(0, 1) * hdot + p_.d(0, 2) * b * alphadot);
  T cm2 = u * u * (p_.d(1, 0) * alpha) + u * (p_.d(1, 1) * hdot + p_.d(1, 2) * b * alphadot);
  const T rate = u / b;
  for (int i = 0; i < order; ++i) {
    const T& x1 = x[kRomLagInputs * i];
    const T& x2 = x[kRomLagInputs * i + 1];
    const Eigen::Matrix<double, 2, 3>& ci = p_.c[i];
    cl2 += u * u * (ci(0, 0) * x1) + u * (ci(0, 1) * x2);
    cm2 += u * u * (ci(1, 0) * x1) + u * (ci(1, 1) * x2);
    const double li = p_.lambda[i];
    out[2 + kRomLagInputs * i] = rate * li * (alpha - x1);
    out[3 + kRomLagInputs * i] = rate * li * (hdot - x2);
  }
  // The separation lags: phi_cl, then phi_cm (those there are).
  int k = kRomLagInputs * order;
  const T uw = u * alpha + hdot + (0.5 - a) * b * alphadot;  // U times the downwash angle.
  for (int out_index = 0; out_index < 2; ++out_index) {
    const bool there = out_index == 0 ? p_.has_phi_cl() : p_.has_phi_cm();
    if (!there) continue;
    const T& phi = x[k];
    const std::vector<double>& poly = out_index == 0 ? p_.cl_poly : p_.cm_poly;
    const std::vector<bool>& used = out_index == 0 ? p_.cl_used : p_.cm_used;
    T& load = out_index == 0 ? cl2 : cm2;
    for (std::size_t p = 0; p < kRomPowers.size(); ++p) {
      if (!used[p]) continue;
      T power = phi;
      for (int e = 1; e < kRomPowers[p]; ++e) power *= phi;
      load += u * u * poly[p] * power;
    }
    out[2 + k] = ((out_index == 0 ? p_.lambda_phi : p_.lambda_phi_cm) / b) * (uw - u * phi);
    ++k;
  }
  const double lift_scale = s_.density * b * s_.span;
  out[0] = lift_scale * cl2;
  out[1] = 2.0 * lift_scale * b * cm2;
}

}  // namespace lcokit::aero
