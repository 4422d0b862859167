// FFTW's planner is not thread-safe: every module that makes or destroys plans takes this lock.
// Header-only use of FFTW below: only modules that link FFTW include this header.
#pragma once

#include <fftw3.h>

#include <mutex>

namespace lcokit {
std::mutex& FftwPlannerMutex();

// A real-to-complex transform of length n on its own FFTW-aligned buffers, its plan made and
// destroyed under the planner lock: fill input(), Execute(), read Power(k) for k < bins().
class RealForwardFft {
 public:
  explicit RealForwardFft(int n)
      : n_(n), in_(fftw_alloc_real(n)), out_(fftw_alloc_complex(n / 2 + 1)) {
    std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    plan_ = fftw_plan_dft_r2c_1d(n, in_, out_, FFTW_ESTIMATE);
  }
  ~RealForwardFft() {
    {
      std::lock_guard<std::mutex> lock(FftwPlannerMutex());
      fftw_destroy_plan(plan_);
    }
    fftw_free(in_);
    fftw_free(out_);
  }
  RealForwardFft(const RealForwardFft&) = delete;
  RealForwardFft& operator=(const RealForwardFft&) = delete;

  int bins() const { return n_ / 2 + 1; }
  double* input() { return in_; }
  void Execute() { fftw_execute(plan_); }
  // |X_k|^2 of the last transform.
  double Power(int k) const { return out_[k][0] * out_[k][0] + out_[k][1] * out_[k][1]; }

 private:
  int n_;
  double* in_;
  fftw_complex* out_;
  fftw_plan plan_;
};
}  // namespace lcokit
