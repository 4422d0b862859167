#include "lcokit/hb/harmonic_balance.h"

#include <fftw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "lcokit/core/fftw_lock.h"

namespace lcokit::hb {

int AutoTimeSamples(int harmonics, int degree) {
  const int need = std::max(32, (degree + 1) * harmonics + 1);
  int n = 1;
  while (n < need) n *= 2;
  return n;
}

void Options::Validate(int num_states) const {
  if (harmonics < 1 || harmonics > 200) {
    throw std::invalid_argument(fmt::format("harmonics = {}: must be in 1..200", harmonics));
  }
  if (time_samples != 0 && time_samples < 2 * harmonics + 1) {
    throw std::invalid_argument(fmt::format(
        "time_samples = {}: must be 0 (auto) or >= 2 H + 1 = {}", time_samples, 2 * harmonics + 1));
  }
  if (nonlinearity_degree < 1) throw std::invalid_argument("nonlinearity_degree must be >= 1");
  if (phase_state < 0 || phase_state >= num_states) {
    throw std::invalid_argument(
        fmt::format("phase_state = {}: the system has {} states", phase_state, num_states));
  }
}

// FFTW plans for one length, shared by every HarmonicBalance of that length (planning costs
// more than a transform: branches build many objects for their aliasing and discretisation
// checks). Plans are executed on each object's own buffers by FFTW's new-array interface, which
// needs buffers with the alignment of the planning ones: all come from fftw_alloc. Kept for
// the life of the process.
struct SharedPlans {
  fftw_plan forward, backward;
};

const SharedPlans& PlansFor(int n) {
  static std::mutex mutex;
  static std::map<int, SharedPlans> plans;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = plans.find(n);
  if (it == plans.end()) {
    double* real = fftw_alloc_real(n);
    fftw_complex* spectrum = fftw_alloc_complex(n / 2 + 1);
    SharedPlans p;
    {
      std::lock_guard<std::mutex> planner(FftwPlannerMutex());
      p.forward = fftw_plan_dft_r2c_1d(n, real, spectrum, FFTW_ESTIMATE);
      p.backward = fftw_plan_dft_c2r_1d(n, spectrum, real, FFTW_ESTIMATE);
    }
    fftw_free(real);
    fftw_free(spectrum);
    it = plans.emplace(n, p).first;
  }
  return it->second;
}

// Buffers for the synthesis (c2r) and projection (r2c) of one state, with the shared plans.
struct HarmonicBalance::Fft {
  int n;
  double* real;
  fftw_complex* spectrum;
  fftw_plan forward, backward;
  explicit Fft(int samples) : n(samples) {
    real = fftw_alloc_real(n);
    spectrum = fftw_alloc_complex(n / 2 + 1);
    const SharedPlans& p = PlansFor(n);
    forward = p.forward;
    backward = p.backward;
  }
  ~Fft() {
    fftw_free(real);
    fftw_free(spectrum);
  }
};

HarmonicBalance::HarmonicBalance(const ParametricSystem& system, const Options& options)
    : system_(system), options_(options) {
  n_ = system.size();
  options_.Validate(n_);
  h_ = options_.harmonics;
  k_ = 2 * h_ + 1;
  samples_ = options_.time_samples > 0 ? options_.time_samples
                                       : AutoTimeSamples(h_, options_.nonlinearity_degree);
  fft_ = std::make_unique<Fft>(samples_);
  work_ = std::make_unique<Work>();
}

HarmonicBalance::~HarmonicBalance() = default;

void HarmonicBalance::MakeSampleMatrices() const {
  if (synthesis_.rows() == samples_) return;
  synthesis_.resize(samples_, k_);
  projection_.resize(k_, samples_);
  for (int m = 0; m < samples_; ++m) {
    const double tau = 2.0 * M_PI * m / samples_;
    synthesis_(m, 0) = 1.0;
    projection_(0, m) = 1.0 / samples_;
    for (int k = 1; k <= h_; ++k) {
      synthesis_(m, 2 * k - 1) = std::cos(k * tau);
      synthesis_(m, 2 * k) = std::sin(k * tau);
      projection_(2 * k - 1, m) = 2.0 * std::cos(k * tau) / samples_;
      projection_(2 * k, m) = 2.0 * std::sin(k * tau) / samples_;
    }
  }
}

const Eigen::MatrixXd& HarmonicBalance::synthesis() const {
  MakeSampleMatrices();
  return synthesis_;
}

const Eigen::MatrixXd& HarmonicBalance::projection() const {
  MakeSampleMatrices();
  return projection_;
}

bool HarmonicBalance::SampleStates(const Eigen::VectorXd& x, Eigen::MatrixXd* y) const {
  y->resize(n_, samples_);
  const int bins = samples_ / 2 + 1;
  for (int j = 0; j < n_; ++j) {
    for (int b = 0; b < bins; ++b) fft_->spectrum[b][0] = fft_->spectrum[b][1] = 0.0;
    fft_->spectrum[0][0] = x[Index(j, 0)];
    for (int k = 1; k <= h_ && k < bins; ++k) {
      // y = sum Re((a_k - i b_k) e^{i k tau}); c2r gives sum over +-k, hence the 1/2.
      fft_->spectrum[k][0] = 0.5 * x[Index(j, 2 * k - 1)];
      fft_->spectrum[k][1] = -0.5 * x[Index(j, 2 * k)];
    }
    fftw_execute_dft_c2r(fft_->backward, fft_->spectrum, fft_->real);
    for (int m = 0; m < samples_; ++m) (*y)(j, m) = fft_->real[m];
  }
  return y->allFinite();
}

void HarmonicBalance::Project(const Eigen::MatrixXd& samples, double* c) const {
  const double scale = 1.0 / samples_;
  for (int j = 0; j < n_; ++j) {
    for (int m = 0; m < samples_; ++m) fft_->real[m] = samples(j, m);
    fftw_execute_dft_r2c(fft_->forward, fft_->real, fft_->spectrum);
    c[Index(j, 0)] = fft_->spectrum[0][0] * scale;
    for (int k = 1; k <= h_; ++k) {
      c[Index(j, 2 * k - 1)] = 2.0 * fft_->spectrum[k][0] * scale;
      c[Index(j, 2 * k)] = -2.0 * fft_->spectrum[k][1] * scale;
    }
  }
}

Eigen::MatrixXd HarmonicBalance::Derivative() const {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(k_, k_);
  for (int k = 1; k <= h_; ++k) {
    d(2 * k - 1, 2 * k) = k;   // d/dtau (b sin k tau) = k b cos k tau
    d(2 * k, 2 * k - 1) = -k;  // d/dtau (a cos k tau) = -k a sin k tau
  }
  return d;
}

bool HarmonicBalance::Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) const {
  Eigen::MatrixXd& y = work_->y;
  if (!SampleStates(x, &y)) return false;
  Eigen::MatrixXd& f = work_->f;
  f.resize(n_, samples_);
  // Column-major: sample m's states and rates are contiguous.
  for (int m = 0; m < samples_; ++m) {
    if (system_.Rhs(y.col(m).data(), lambda, f.col(m).data()) != EvalStatus::kOk) return false;
  }
  r->resize(size());
  Project(f, r->data());
  const double omega = Frequency(x);
  for (int j = 0; j < n_; ++j) {
    for (int k = 1; k <= h_; ++k) {
      // (omega D Y)_ck = omega k Y_sk, (omega D Y)_sk = -omega k Y_ck; R = omega D Y - F.
      const double ck = x[Index(j, 2 * k - 1)], sk = x[Index(j, 2 * k)];
      (*r)[Index(j, 2 * k - 1)] = omega * k * sk - (*r)[Index(j, 2 * k - 1)];
      (*r)[Index(j, 2 * k)] = -omega * k * ck - (*r)[Index(j, 2 * k)];
    }
    (*r)[Index(j, 0)] = -(*r)[Index(j, 0)];
  }
  (*r)[n_ * k_] = x[Index(options_.phase_state, 2)];
  return r->allFinite();
}

bool HarmonicBalance::CoefficientJacobian(const Eigen::VectorXd& x, double lambda,
                                          Eigen::MatrixXd* dfdy_hat,
                                          Eigen::VectorXd* dfdl_hat) const {
  // The Jacobian at the same point as the last call (a branch point's tangent, then its Hill
  // stability): the cached copy.
  Work& w = *work_;
  for (const CachedJacobian& c : w.cache) {
    if (lambda == c.lambda && x.size() == c.x.size() && x == c.x) {
      *dfdy_hat = c.a;
      if (dfdl_hat != nullptr) *dfdl_hat = c.al;
      return true;
    }
  }
  Eigen::MatrixXd& y = w.y;
  if (!SampleStates(x, &y)) return false;
  // Jacobian entries along the orbit: row i * n + j holds df_i/dy_j over the samples.
  Eigen::MatrixXd& entries = w.entries;
  entries.resize(n_ * n_, samples_);
  Eigen::MatrixXd& dfdl = w.f;
  dfdl.resize(n_, samples_);
  Eigen::MatrixXd& jm = w.jm;
  Eigen::VectorXd& lm = w.lm;
  for (int m = 0; m < samples_; ++m) {
    if (system_.Jacobian(y.col(m).data(), lambda, &jm, &lm) != EvalStatus::kOk) return false;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) entries(i * n_ + j, m) = jm(i, j);
    }
    dfdl.col(m) = lm;
  }
  // Each block maps the coefficients of y_j to those of the projection of J_ij(tau) y_j. With
  // G_l the DFT coefficients of J_ij over the samples (exactly what P diag(J_ij) B sees,
  // aliasing included) and complex Y_k = (a_k - i b_k) / 2, the product has
  // Z_p = sum_k G_{p-k} Y_k: assembled in O(N log N + K^2) per block instead of O(N K^2).
  dfdy_hat->setZero(n_ * k_, n_ * k_);
  const int bins = samples_ / 2 + 1;
  std::vector<std::complex<double>> g(4 * h_ + 1);  // G_l, l = -2H..2H
  auto G = [&](int l) { return g[l + 2 * h_]; };
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      const auto e = entries.row(i * n_ + j);
      if (e.cwiseAbs().maxCoeff() == 0.0) continue;
      for (int m = 0; m < samples_; ++m) fft_->real[m] = e[m];
      fftw_execute_dft_r2c(fft_->forward, fft_->real, fft_->spectrum);
      for (int l = 0; l <= 2 * h_; ++l) {
        // Frequencies beyond N/2 alias onto N - l (conjugate).
        const int idx = l % samples_;
        std::complex<double> v =
            idx < bins ? std::complex<double>(fft_->spectrum[idx][0], fft_->spectrum[idx][1])
                       : std::conj(std::complex<double>(fft_->spectrum[samples_ - idx][0],
                                                        fft_->spectrum[samples_ - idx][1]));
        v /= samples_;
        g[l + 2 * h_] = v;
        g[-l + 2 * h_] = std::conj(v);
      }
      Eigen::Block<Eigen::MatrixXd> block = dfdy_hat->block(i * k_, j * k_, k_, k_);
      for (int p = 0; p <= h_; ++p) {
        // dZ_p / d(column): mean a0 -> G_p; a_k -> (G_{p-k} + G_{p+k}) / 2;
        // b_k -> i (G_{p+k} - G_{p-k}) / 2.
        for (int c = 0; c < k_; ++c) {
          std::complex<double> dz;
          if (c == 0) {
            dz = G(p);
          } else {
            const int k = (c + 1) / 2;
            if (c % 2 == 1)
              dz = 0.5 * (G(p - k) + G(p + k));
            else
              dz = std::complex<double>(0.0, 0.5) * (G(p + k) - G(p - k));
          }
          if (p == 0) {
            block(0, c) = dz.real();
          } else {
            block(2 * p - 1, c) = 2.0 * dz.real();
            block(2 * p, c) = -2.0 * dz.imag();
          }
        }
      }
    }
  }
  if (!dfdy_hat->allFinite()) return false;
  // Into the cache (the oldest entry replaced), dF/dlambda with it even when not asked for.
  if (static_cast<int>(w.cache.size()) < kCachedJacobians) {
    w.cache.emplace_back();
    w.next_slot = static_cast<int>(w.cache.size()) - 1;
  }
  CachedJacobian& c = w.cache[w.next_slot];
  w.next_slot = (w.next_slot + 1) % kCachedJacobians;
  c.al.resize(n_ * k_);
  Project(dfdl, c.al.data());
  if (dfdl_hat != nullptr) *dfdl_hat = c.al;
  c.a = *dfdy_hat;
  c.x = x;
  c.lambda = lambda;
  return true;
}

bool HarmonicBalance::Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* jx,
                               Eigen::VectorXd* jlambda) const {
  Eigen::MatrixXd a;
  Eigen::VectorXd al;
  if (!CoefficientJacobian(x, lambda, &a, &al)) return false;
  const int m = size();
  const double omega = Frequency(x);
  const Eigen::MatrixXd d = Derivative();
  jx->setZero(m, m);
  jx->topLeftCorner(n_ * k_, n_ * k_) = -a;
  for (int j = 0; j < n_; ++j) {
    jx->block(j * k_, j * k_, k_, k_) += omega * d;
    // dR/domega = D Y.
    jx->block(j * k_, n_ * k_, k_, 1) = d * x.segment(j * k_, k_);
  }
  (*jx)(n_ * k_, Index(options_.phase_state, 2)) = 1.0;
  jlambda->setZero(m);
  jlambda->head(n_ * k_) = -al;
  return jx->allFinite();
}

Eigen::MatrixXd HarmonicBalance::Evaluate(const Eigen::VectorXd& x, int points) const {
  Eigen::MatrixXd y(n_, points);
  for (int p = 0; p < points; ++p) {
    const double tau = 2.0 * M_PI * p / points;
    for (int j = 0; j < n_; ++j) {
      double v = x[Index(j, 0)];
      for (int k = 1; k <= h_; ++k) {
        v += x[Index(j, 2 * k - 1)] * std::cos(k * tau) + x[Index(j, 2 * k)] * std::sin(k * tau);
      }
      y(j, p) = v;
    }
  }
  return y;
}

double HarmonicBalance::HarmonicAmplitude(const Eigen::VectorXd& x, int state, int k) const {
  return std::hypot(x[Index(state, 2 * k - 1)], x[Index(state, 2 * k)]);
}

double HarmonicBalance::HalfPeakToPeak(const Eigen::VectorXd& x, int state) const {
  // The state at `points` equispaced tau by one inverse FFT (the plan made on first use), 16
  // per period of the highest harmonic.
  int points = 64;
  while (points < 16 * h_) points *= 2;
  if (!fine_fft_) fine_fft_ = std::make_unique<Fft>(points);
  const int bins = points / 2 + 1;
  for (int b = 0; b < bins; ++b) fine_fft_->spectrum[b][0] = fine_fft_->spectrum[b][1] = 0.0;
  fine_fft_->spectrum[0][0] = x[Index(state, 0)];
  for (int k = 1; k <= h_; ++k) {
    fine_fft_->spectrum[k][0] = 0.5 * x[Index(state, 2 * k - 1)];
    fine_fft_->spectrum[k][1] = -0.5 * x[Index(state, 2 * k)];
  }
  fftw_execute_dft_c2r(fine_fft_->backward, fine_fft_->spectrum, fine_fft_->real);
  const double* v = fine_fft_->real;
  // Between samples a trig polynomial departs from its sampled extreme by at most
  // (dtau / 2)^2 / 2 max |y''| <= dtau^2 / 8 sum k^2 |c_k|: every sampled local extreme within
  // that of the sampled maximum (minimum) may hide the true one and is refined by Newton on
  // dy/dtau = 0, with e^{i k tau} by recurrence (one sincos per Newton step).
  double curvature = 0.0;
  for (int k = 1; k <= h_; ++k) curvature += k * k * HarmonicAmplitude(x, state, k);
  const double dtau = 2.0 * M_PI / points;
  const double margin = dtau * dtau / 8.0 * curvature * (1.0 + 1e-12) + 1e-300;
  auto value_at = [&](double tau, double* d1, double* d2) {
    const std::complex<double> step = std::polar(1.0, tau);
    std::complex<double> e = step;
    double s = x[Index(state, 0)], a1 = 0.0, a2 = 0.0;
    for (int k = 1; k <= h_; ++k, e *= step) {
      const double a = x[Index(state, 2 * k - 1)], b = x[Index(state, 2 * k)];
      // a cos k tau + b sin k tau, and its derivatives in tau.
      s += a * e.real() + b * e.imag();
      a1 += k * (-a * e.imag() + b * e.real());
      a2 += -k * k * (a * e.real() + b * e.imag());
    }
    *d1 = a1;
    *d2 = a2;
    return s;
  };
  auto refine = [&](double tau) {
    double d1 = 0.0, d2 = 0.0, s = value_at(tau, &d1, &d2);
    for (int it = 0; it < 8 && d2 != 0.0; ++it) {
      const double step = d1 / d2;
      if (!(std::abs(step) <= dtau)) break;  // Stay in the sample's own interval.
      tau -= step;
      s = value_at(tau, &d1, &d2);
      if (std::abs(step) < 1e-14) break;
    }
    return s;
  };
  const double vmax = *std::max_element(v, v + points), vmin = *std::min_element(v, v + points);
  double top = vmax, bottom = vmin;
  for (int i = 0; i < points; ++i) {
    const double prev = v[(i + points - 1) % points], next = v[(i + 1) % points];
    if (v[i] >= prev && v[i] >= next && v[i] >= vmax - margin)
      top = std::max(top, refine(dtau * i));
    if (v[i] <= prev && v[i] <= next && v[i] <= vmin + margin)
      bottom = std::min(bottom, refine(dtau * i));
  }
  return 0.5 * (top - bottom);
}

double HarmonicBalance::TruncationEstimate(const Eigen::VectorXd& x) const {
  double worst = 0.0;
  for (int j = 0; j < n_; ++j) {
    double biggest = 0.0;
    for (int k = 1; k <= h_; ++k) biggest = std::max(biggest, HarmonicAmplitude(x, j, k));
    if (biggest > 0.0) worst = std::max(worst, HarmonicAmplitude(x, j, h_) / biggest);
  }
  return worst;
}

Eigen::VectorXd HarmonicBalance::FromSamples(const Eigen::MatrixXd& samples, double omega) const {
  const int m_samples = static_cast<int>(samples.cols());
  if (samples.rows() != n_ || m_samples < 2 * h_ + 1) {
    throw std::invalid_argument(fmt::format("FromSamples: need {} x >= {} samples, got {} x {}", n_,
                                            2 * h_ + 1, samples.rows(), m_samples));
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  for (int j = 0; j < n_; ++j) {
    x[Index(j, 0)] = samples.row(j).mean();
    for (int k = 1; k <= h_; ++k) {
      double a = 0.0, b = 0.0;
      for (int p = 0; p < m_samples; ++p) {
        const double tau = 2.0 * M_PI * p / m_samples;
        a += samples(j, p) * std::cos(k * tau);
        b += samples(j, p) * std::sin(k * tau);
      }
      x[Index(j, 2 * k - 1)] = 2.0 * a / m_samples;
      x[Index(j, 2 * k)] = 2.0 * b / m_samples;
    }
  }
  // Shift time so that the phase state's first harmonic is a pure cosine: with
  // c_k = a_k - i b_k, y(tau + phi) has coefficients c_k e^{i k phi}.
  const int p = options_.phase_state;
  const double phi = std::atan2(x[Index(p, 2)], x[Index(p, 1)]);  // arg(a - i b) = -atan2(b, a)
  for (int j = 0; j < n_; ++j) {
    for (int k = 1; k <= h_; ++k) {
      const std::complex<double> c(x[Index(j, 2 * k - 1)], -x[Index(j, 2 * k)]);
      const std::complex<double> shifted = c * std::polar(1.0, k * phi);
      x[Index(j, 2 * k - 1)] = shifted.real();
      x[Index(j, 2 * k)] = -shifted.imag();
    }
  }
  x[n_ * k_] = omega;
  return x;
}

Eigen::VectorXd HarmonicBalance::FromEigenvector(const Eigen::VectorXd& y_equilibrium,
                                                 const Eigen::VectorXcd& v, double omega,
                                                 double amplitude) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  const int p = options_.phase_state;
  // Rotate v so that its phase-state component is real and positive, scale to `amplitude` there.
  const std::complex<double> vp = v[p];
  const double scale = std::abs(vp) > 0.0 ? amplitude / std::abs(vp) : amplitude / v.norm();
  const std::complex<double> rotation = std::abs(vp) > 0.0 ? std::conj(vp) / std::abs(vp) : 1.0;
  for (int j = 0; j < n_; ++j) {
    const std::complex<double> c = v[j] * rotation * scale;
    x[Index(j, 0)] = y_equilibrium[j];
    // Re(c e^{i tau}) = Re c cos tau - Im c sin tau.
    x[Index(j, 1)] = c.real();
    x[Index(j, 2)] = -c.imag();
  }
  x[Index(p, 2)] = 0.0;
  x[n_ * k_] = omega;
  return x;
}

Eigen::VectorXd HarmonicBalance::Resized(const Eigen::VectorXd& x, int from_harmonics) const {
  const int kf = 2 * from_harmonics + 1;
  Eigen::VectorXd out = Eigen::VectorXd::Zero(size());
  for (int j = 0; j < n_; ++j) {
    for (int c = 0; c < std::min(kf, k_); ++c) out[Index(j, c)] = x[j * kf + c];
  }
  out[n_ * k_] = x[n_ * kf];
  return out;
}

namespace {

// LU with partial pivoting of an upper Hessenberg matrix minus a shift: O(m^2) instead of
// O(m^3), as each column has one entry below the diagonal.
template <typename S>
class ShiftedHessenbergLu {
 public:
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  ShiftedHessenbergLu(const Eigen::MatrixXd& hessenberg, S shift, double scale)
      : u_(hessenberg.template cast<S>()),
        m_(static_cast<int>(hessenberg.rows())),
        multiplier_(m_, S(0.0)),
        swapped_(m_, false) {
    u_.diagonal().array() -= shift;
    for (int j = 0; j + 1 < m_; ++j) {
      if (std::abs(u_(j + 1, j)) > std::abs(u_(j, j))) {
        u_.row(j).segment(j, m_ - j).swap(u_.row(j + 1).segment(j, m_ - j));
        swapped_[j] = true;
      }
      // An exact zero pivot (the shift is an eigenvalue): perturb it, as inverse iteration does.
      if (u_(j, j) == S(0.0)) u_(j, j) = S(1e-300 + 1e-16 * scale);
      const S l = u_(j + 1, j) / u_(j, j);
      multiplier_[j] = l;
      u_.row(j + 1).segment(j, m_ - j) -= l * u_.row(j).segment(j, m_ - j);
    }
    if (u_(m_ - 1, m_ - 1) == S(0.0)) u_(m_ - 1, m_ - 1) = S(1e-300 + 1e-16 * scale);
  }
  Vec Solve(Vec b) const {
    for (int j = 0; j + 1 < m_; ++j) {
      if (swapped_[j]) std::swap(b[j], b[j + 1]);
      b[j + 1] -= multiplier_[j] * b[j];
    }
    u_.template triangularView<Eigen::Upper>().solveInPlace(b);
    return b;
  }

 private:
  Mat u_;
  int m_;
  std::vector<S> multiplier_;
  std::vector<bool> swapped_;
};

// The eigenvalue of the upper Hessenberg matrix `h` nearest `shift` by inverse iteration (real
// or complex arithmetic as the shift). Converged when the eigen-residual |h v - theta v|
// (|v| = 1) is below 1e-10 of `scale` (|h|_max); false if not within 40 iterations (the caller
// falls back on the QR of the whole spectrum).
template <typename S>
bool InverseIteration(const Eigen::MatrixXd& h, S shift, double scale,
                      std::complex<double>* value) {
  using Vec = typename ShiftedHessenbergLu<S>::Vec;
  const int m = static_cast<int>(h.rows());
  const ShiftedHessenbergLu<S> lu(h, shift, scale);
  // A start vector with every component present (no accidental orthogonality).
  Vec v(m);
  for (int i = 0; i < m; ++i) v[i] = S(1.0 + 0.5 * std::sin(1.7 * i + 0.3));
  v.normalize();
  constexpr int kMaxIterations = 40;
  for (int it = 0; it < kMaxIterations; ++it) {
    const Vec w = lu.Solve(v);
    const S vw = v.dot(w);  // ~ 1 / (lambda - shift) once v is the eigenvector
    if (!(std::abs(vw) > 0.0) || !w.allFinite()) return false;
    const S theta = shift + S(1.0) / vw;
    // With u = w / |w|: (h - theta) u = (v - (theta - shift) w) / |w|, no product with h.
    const double wn = w.norm();
    const double residual = (v - (theta - shift) * w).norm() / wn;
    v = w / wn;
    if (residual <= 1e-10 * scale) {
      *value = std::complex<double>(theta);
      return true;
    }
  }
  return false;
}

}  // namespace

Floquet HarmonicBalance::HillFloquet(const Eigen::VectorXd& x, double lambda, double tolerance,
                                     const Floquet* guess) const {
  Floquet result;
  Eigen::MatrixXd a;
  if (!CoefficientJacobian(x, lambda, &a, nullptr)) return result;
  const double omega = Frequency(x);
  // Liouville: the exponents' real parts add up to the mean of trace(df/dy) over the orbit,
  // the sum of the mean coefficients of the diagonal entries.
  double mean_trace = 0.0;
  for (int j = 0; j < n_; ++j) mean_trace += a(j * k_, j * k_);
  const Eigen::MatrixXd d = Derivative();
  for (int j = 0; j < n_; ++j) a.block(j * k_, j * k_, k_, k_) -= omega * d;
  const double period = 2.0 * M_PI / omega;

  // Keeps, in the given order, one exponent per multiplier: a copy differs from a chosen
  // exponent by i m omega with m a nonzero integer (a genuinely repeated multiplier, as the
  // trivial one and the family direction of a conservative system, differs by m = 0 and is
  // kept). Returns the number chosen.
  std::vector<std::complex<double>> raw(n_);
  auto select = [&](const Eigen::VectorXcd& all, const std::vector<int>& order) {
    result.exponents.resize(n_);
    result.multipliers.resize(n_);
    int chosen = 0;
    for (std::size_t idx = 0; idx < order.size() && chosen < n_; ++idx) {
      const std::complex<double> sigma = all[order[idx]];
      bool duplicate = false;
      for (int c = 0; c < chosen; ++c) {
        const std::complex<double> dd = sigma - raw[c];
        const double m = std::round(dd.imag() / omega);
        if (m != 0.0 && std::abs(dd.real()) <= 1e-6 * (1.0 + std::abs(sigma.real())) &&
            std::abs(dd.imag() - m * omega) <= 1e-6 * omega) {
          duplicate = true;
        }
      }
      if (duplicate) continue;
      raw[chosen] = sigma;
      // Represent the exponent with |Im| <= omega / 2.
      const double shift = std::round(sigma.imag() / omega);
      result.exponents[chosen] = std::complex<double>(sigma.real(), sigma.imag() - shift * omega);
      result.multipliers[chosen] = std::exp(sigma * period);
      ++chosen;
    }
    return chosen;
  };
  auto liouville_holds = [&]() {
    double sum = 0.0, scale = 1.0 + std::abs(mean_trace);
    for (int i = 0; i < n_; ++i) {
      sum += result.exponents[i].real();
      scale += std::abs(result.exponents[i].real());
    }
    // Truncation leaves the strongly damped exponents inaccurate by ~1e-4 of the sum; a wrong
    // pick (a spurious eigenvalue, or a missed exponent) is off by O(1) of it.
    return std::abs(sum - mean_trace) <= 1e-3 * scale;
  };

  // Tracked path: the Hill eigenvalues nearest the exponents of a neighbouring solution, by
  // inverse iteration (an LU per exponent, one for each conjugate pair, instead of the QR of the
  // whole spectrum). Accepted under the same conditions as the fast path below: n distinct
  // multipliers and Liouville's identity.
  bool done = false;
  if (guess != nullptr && guess->exponents.size() == n_) {
    // Inverse iteration on the Hessenberg form (same eigenvalues): O(m^2) per shift.
    const Eigen::MatrixXd hess = Eigen::HessenbergDecomposition<Eigen::MatrixXd>(a).matrixH();
    const double scale = a.cwiseAbs().maxCoeff();
    Eigen::VectorXcd found(n_);
    std::vector<int> order(n_);
    std::vector<bool> have(n_, false);
    bool ok = true;
    for (int i = 0; i < n_ && ok; ++i) {
      if (have[i]) continue;
      const std::complex<double> s0 = guess->exponents[i];
      const bool real = std::abs(s0.imag()) <= 1e-8 * (1.0 + std::abs(s0));
      std::complex<double> value;
      ok = real ? InverseIteration<double>(hess, s0.real(), scale, &value)
                : InverseIteration<std::complex<double>>(hess, s0, scale, &value);
      if (!ok) break;
      found[i] = value;
      have[i] = true;
      // The conjugate partner (the guess holds no copies: select() dropped them).
      if (!real) {
        for (int j = i + 1; j < n_; ++j) {
          const std::complex<double> d = guess->exponents[j] - std::conj(s0);
          if (!have[j] && std::abs(d) <= 1e-6 * (1.0 + std::abs(s0))) {
            found[j] = std::conj(value);
            have[j] = true;
            break;
          }
        }
      }
    }
    // Each exponent must have stayed nearer its own guess than half the distance to any other
    // guess, and the n found must be distinct: two guesses drawn to the same eigenvalue (close
    // exponents, as the trivial one and a slow one next to a Hopf point) would pass Liouville's
    // test with one exponent missed.
    for (int i = 0; i < n_ && ok; ++i) {
      for (int j = 0; j < n_ && ok; ++j) {
        if (i == j) continue;
        const double gap = std::abs(guess->exponents[i] - guess->exponents[j]);
        if (std::abs(found[i] - guess->exponents[i]) >= 0.5 * gap) ok = false;
        if (std::abs(found[i] - found[j]) <= 1e-6 * (1.0 + std::abs(found[i]))) ok = false;
      }
    }
    if (ok) {
      for (int i = 0; i < n_; ++i) order[i] = i;
      done = select(found, order) == n_ && liouville_holds();
    }
  }
  // Fast path: eigenvalues only, the n with the smallest |Im| (one per multiplier). Accepted
  // when Liouville's identity confirms the choice to 1e-3 (a spurious eigenvalue or a missed
  // exponent changes the sum of real parts by O(1); a copy does not change the multiplier).
  if (!done) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(a, false);
    const Eigen::VectorXcd all = solver.eigenvalues();
    std::vector<int> order(all.size());
    for (int i = 0; i < static_cast<int>(all.size()); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
      return std::abs(all[p].imag()) < std::abs(all[q].imag());
    });
    done = select(all, order) == n_ && liouville_holds();
  }
  if (!done) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(a, true);
    const Eigen::VectorXcd all = solver.eigenvalues();
    const Eigen::MatrixXcd vectors = solver.eigenvectors();
    // The physical representative has the eigenvector centred on harmonic 0: written in
    // complex exponentials, P(tau) = sum_k P_k e^{i k tau}, a copy shifted by i m omega is
    // centred on k = -m. Sort by |sum k |P_k|^2 / sum |P_k|^2| (Lazarus & Thomas, 2010).
    const int size = static_cast<int>(all.size());
    std::vector<double> spread(size, 0.0);
    for (int e = 0; e < size; ++e) {
      double num = 0.0, den = 0.0;
      for (int j = 0; j < n_; ++j) {
        den += std::norm(vectors(j * k_, e));
        for (int k = 1; k <= h_; ++k) {
          const std::complex<double> ca = vectors(j * k_ + 2 * k - 1, e),
                                     cb = vectors(j * k_ + 2 * k, e);
          const std::complex<double> i(0.0, 1.0);
          const double plus = std::norm(0.5 * (ca - i * cb)),
                       minus = std::norm(0.5 * (ca + i * cb));
          num += k * (plus - minus);
          den += plus + minus;
        }
      }
      spread[e] = den > 0.0 ? std::abs(num / den) : 1e300;
    }
    std::vector<int> order(size);
    for (int i = 0; i < size; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](int p, int q) { return spread[p] < spread[q]; });
    const int chosen = select(all, order);
    result.exponents.conservativeResize(chosen);
    result.multipliers.conservativeResize(chosen);
  }
  result.liouville_residual = 0.0;
  {
    double sum = 0.0;
    for (int i = 0; i < result.exponents.size(); ++i) sum += result.exponents[i].real();
    result.liouville_residual = std::abs(sum - mean_trace) / (1.0 + std::abs(mean_trace));
  }
  double closest = 1e300;
  for (int i = 0; i < result.exponents.size(); ++i) {
    if (std::abs(result.exponents[i]) < closest) {
      closest = std::abs(result.exponents[i]);
      result.trivial = i;
    }
  }
  result.max_modulus = 0.0;
  double nearest_to_circle = 1e300;
  for (int i = 0; i < result.multipliers.size(); ++i) {
    if (i == result.trivial) continue;
    const double mod = std::abs(result.multipliers[i]);
    result.max_modulus = std::max(result.max_modulus, mod);
    if (std::abs(mod - 1.0) < nearest_to_circle) {
      nearest_to_circle = std::abs(mod - 1.0);
      result.critical = result.multipliers[i];
    }
  }
  result.stable = result.max_modulus < 1.0 + tolerance;
  return result;
}

}  // namespace lcokit::hb
