#include "lcokit/continuation/continuation.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace lcokit::continuation {
namespace {

double MaxNorm(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// Newton's method with a halving line search on the max-norm of the residual, for any square
// system given as residual(x, &r) and jacobian(x, &j) (both false when not computable), with
// chord steps on a kept factorisation while they contract (NewtonOptions::chord_contraction).
template <class ResidualFn, class JacobianFn>
NewtonSummary NewtonLoop(Eigen::VectorXd* x, const ResidualFn& residual,
                         const JacobianFn& jacobian, const NewtonOptions& o,
                         Factorisation* chord) {
  NewtonSummary s;
  Eigen::VectorXd r;
  if (!residual(*x, &r) || !r.allFinite()) {
    s.status = NewtonStatus::kDiverged;
    return s;
  }
  double norm = MaxNorm(r);
  s.residual_norm = norm;
  if (norm < o.residual_tolerance) {
    s.status = NewtonStatus::kConverged;
    return s;
  }
  Factorisation local;
  Factorisation& f = chord != nullptr ? *chord : local;
  const bool use_chord = o.chord_contraction > 0.0;
  if (!use_chord || f.lu.rows() != x->size()) f.valid = false;
  Eigen::MatrixXd j;
  Eigen::VectorXd dx, trial, rt;
  for (s.iterations = 0; s.iterations < o.max_iterations; ++s.iterations) {
    const bool fresh = !f.valid || !use_chord;
    if (fresh) {
      if (!jacobian(*x, &j)) {
        s.status = NewtonStatus::kDiverged;
        return s;
      }
      f.lu.compute(j);
      f.valid = true;
      ++s.factorisations;
    }
    dx = f.lu.solve(-r);
    if (!dx.allFinite()) {
      f.valid = false;
      if (!fresh) continue;  // A stale factorisation: refactorise here.
      s.status = NewtonStatus::kSingular;
      return s;
    }
    double factor = 1.0;
    bool ok = false;
    if (!fresh) {
      // A chord step is taken whole or not at all.
      trial = *x + dx;
      ok = residual(trial, &rt) && rt.allFinite() && MaxNorm(rt) <= o.chord_contraction * norm;
      if (!ok) {
        f.valid = false;
        continue;
      }
    } else {
      for (int b = 0; b <= (o.line_search ? o.max_backtracks : 0); ++b) {
        trial = *x + factor * dx;
        if (residual(trial, &rt) && rt.allFinite() &&
            (!o.line_search || MaxNorm(rt) < norm || b == o.max_backtracks)) {
          ok = true;
          break;
        }
        factor *= 0.5;
      }
    }
    if (!ok) {
      s.status = NewtonStatus::kDiverged;
      return s;
    }
    *x = trial;
    r = rt;
    norm = MaxNorm(r);
    s.residual_norm = norm;
    // The step test (a Newton step at the rounding floor) only for Newton steps: a chord step
    // is short because it is a contraction, not because the residual cannot fall further.
    const double step = MaxNorm(factor * dx) / (1.0 + MaxNorm(*x));
    if (norm < o.residual_tolerance ||
        (fresh && step < o.step_tolerance && norm < 1e3 * o.residual_tolerance)) {
      s.iterations += 1;
      s.status = NewtonStatus::kConverged;
      return s;
    }
  }
  s.status = NewtonStatus::kNoConvergence;
  return s;
}

// Bordered system of the corrector: [R(z); t.W(z - zp)].
struct Corrector {
  const Problem& problem;
  Eigen::VectorXd weights;  // m + 1, last = parameter weight.

  bool Residual(const Eigen::VectorXd& z, const Eigen::VectorXd& zp, const Eigen::VectorXd& t,
                Eigen::VectorXd* r) const {
    const int m = problem.size();
    Eigen::VectorXd rm;
    if (!problem.Residual(z.head(m), z[m], &rm)) return false;
    r->resize(m + 1);
    r->head(m) = rm;
    (*r)[m] = t.cwiseProduct(weights).dot(z - zp);
    return rm.allFinite();
  }

  bool Jacobian(const Eigen::VectorXd& z, const Eigen::VectorXd& t, Eigen::MatrixXd* j) const {
    const int m = problem.size();
    Eigen::MatrixXd jx;
    Eigen::VectorXd jl;
    if (!problem.Jacobian(z.head(m), z[m], &jx, &jl)) return false;
    j->resize(m + 1, m + 1);
    j->topLeftCorner(m, m) = jx;
    j->topRightCorner(m, 1) = jl;
    j->row(m) = t.cwiseProduct(weights).transpose();
    return true;
  }

  NewtonSummary Solve(Eigen::VectorXd* z, const Eigen::VectorXd& zp, const Eigen::VectorXd& t,
                      const NewtonOptions& o, Factorisation* chord) const {
    return NewtonLoop(
        z, [&](const Eigen::VectorXd& x, Eigen::VectorXd* r) { return Residual(x, zp, t, r); },
        [&](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { return Jacobian(x, t, j); }, o,
        chord);
  }
};

Eigen::VectorXd AllWeights(const Problem& p) {
  Eigen::VectorXd w(p.size() + 1);
  w.head(p.size()) = p.Weights();
  w[p.size()] = p.ParameterWeight();
  return w;
}

}  // namespace

std::string ToString(NewtonStatus status) {
  switch (status) {
    case NewtonStatus::kConverged: return "converged";
    case NewtonStatus::kNoConvergence: return "no convergence";
    case NewtonStatus::kDiverged: return "diverged";
    case NewtonStatus::kSingular: return "singular Jacobian";
  }
  return "?";
}

std::string ToString(Termination t) {
  switch (t) {
    case Termination::kReachedBoundary: return "reached the end of the range";
    case Termination::kMaxPoints: return "maximum number of points";
    case Termination::kStepTooSmall: return "step too small: branch lost";
    case Termination::kStartFailed: return "start point did not converge";
  }
  return "?";
}

void NewtonOptions::Validate() const {
  if (max_iterations < 1) throw std::invalid_argument("newton.max_iterations must be >= 1");
  if (!(residual_tolerance > 0.0)) throw std::invalid_argument("newton.residual_tolerance must be > 0");
  if (!(chord_contraction >= 0.0 && chord_contraction < 1.0)) {
    throw std::invalid_argument(
        fmt::format("newton.chord_contraction = {}: must be in [0, 1)", chord_contraction));
  }
}

void Options::Validate() const {
  newton.Validate();
  if (!(min_step > 0.0 && min_step <= initial_step && initial_step <= max_step)) {
    throw std::invalid_argument(fmt::format(
        "continuation steps: need 0 < min_step ({}) <= initial_step ({}) <= max_step ({})",
        min_step, initial_step, max_step));
  }
  if (!(growth >= 1.0)) throw std::invalid_argument("continuation growth must be >= 1");
  if (max_points < 1) throw std::invalid_argument("continuation max_points must be >= 1");
  if (!(lambda_min <= lambda_max)) throw std::invalid_argument("lambda_min must be <= lambda_max");
}

NewtonSummary SolveAtFixedParameter(const Problem& problem, double lambda, Eigen::VectorXd* x,
                                    const NewtonOptions& o, Factorisation* chord) {
  Eigen::VectorXd jl;
  return NewtonLoop(
      x, [&](const Eigen::VectorXd& y, Eigen::VectorXd* r) { return problem.Residual(y, lambda, r); },
      [&](const Eigen::VectorXd& y, Eigen::MatrixXd* j) { return problem.Jacobian(y, lambda, j, &jl); },
      o, chord);
}

bool Tangent(const Problem& problem, const Eigen::VectorXd& x, double lambda,
             const Eigen::VectorXd& orientation, Eigen::VectorXd* tangent,
             Factorisation* factorisation) {
  const int m = problem.size();
  Eigen::MatrixXd jx;
  Eigen::VectorXd jl;
  if (!problem.Jacobian(x, lambda, &jx, &jl)) return false;
  const Eigen::VectorXd w = AllWeights(problem);
  // Solve [J; o^T W] t = [0; 1]: the tangent in the null space of J = [jx jl].
  Eigen::MatrixXd a(m + 1, m + 1);
  a.topLeftCorner(m, m) = jx;
  a.topRightCorner(m, 1) = jl;
  a.row(m) = orientation.cwiseProduct(w).transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m + 1);
  rhs[m] = 1.0;
  Factorisation local;
  Factorisation& f = factorisation != nullptr ? *factorisation : local;
  f.lu.compute(a);
  f.valid = true;
  Eigen::VectorXd t = f.lu.solve(rhs);
  if (!t.allFinite() || t.norm() == 0.0) {
    // Orientation orthogonal to the null space (should not happen): fall back on the SVD.
    Eigen::MatrixXd j(m, m + 1);
    j << jx, jl;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeFullV);
    t = svd.matrixV().col(m);
  }
  const double norm = std::sqrt(t.cwiseProduct(w).dot(t));
  t /= norm;
  if (t.cwiseProduct(w).dot(orientation) < 0.0) t = -t;
  *tangent = t;
  return t.allFinite();
}

Summary Continue(const Problem& problem, const Eigen::VectorXd& x0, double lambda0,
                 const Options& o, const Eigen::VectorXd& initial_tangent) {
  o.Validate();
  const int m = problem.size();
  const Eigen::VectorXd w = AllWeights(problem);
  Summary summary;
  Corrector corrector{problem, w};
  // The bordered matrix of the latest tangent: the chord matrix of the next corrector (its last
  // row is the orientation, the tangent of the point before: close to the corrector's).
  Factorisation chord;

  // The start point, converged at fixed lambda.
  Point start;
  start.x = x0;
  start.lambda = lambda0;
  const bool have_tangent = initial_tangent.size() == m + 1;
  if (!have_tangent) {
    const NewtonSummary ns = SolveAtFixedParameter(problem, lambda0, &start.x, o.newton);
    if (!ns.converged()) {
      summary.termination = Termination::kStartFailed;
      summary.message = fmt::format("start point at {} = {:g}: Newton {} (residual {:.3g})",
                                    "lambda", lambda0, ToString(ns.status), ns.residual_norm);
      return summary;
    }
    start.newton_iterations = ns.iterations;
    Eigen::VectorXd orientation = Eigen::VectorXd::Zero(m + 1);
    orientation[m] = o.direction >= 0 ? 1.0 : -1.0;
    if (!Tangent(problem, start.x, lambda0, orientation, &start.tangent, &chord)) {
      summary.termination = Termination::kStartFailed;
      summary.message = "no tangent at the start point";
      return summary;
    }
  } else {
    start.tangent = initial_tangent / std::sqrt(initial_tangent.cwiseProduct(w).dot(initial_tangent));
  }
  summary.points.push_back(start);
  if (o.accept && !o.accept(start)) {
    summary.termination = Termination::kReachedBoundary;
    summary.message = "stopped at the start point";
    return summary;
  }

  double h = o.initial_step;
  summary.min_step_used = h;
  while (static_cast<int>(summary.points.size()) < o.max_points) {
    const Point& last = summary.points.back();
    Eigen::VectorXd z0(m + 1);
    z0 << last.x, last.lambda;
    Eigen::VectorXd zp = z0 + h * last.tangent;
    Eigen::VectorXd z = zp;
    const NewtonSummary ns = corrector.Solve(&z, zp, last.tangent, o.newton, &chord);
    summary.newton_iterations += ns.iterations;
    bool accepted = ns.converged();
    Point next;
    if (accepted) {
      next.x = z.head(m);
      next.lambda = z[m];
      next.newton_iterations = ns.iterations;
      next.step = h;
      accepted = Tangent(problem, next.x, next.lambda, last.tangent, &next.tangent, &chord);
      // Reject steps that turn the branch sharply (a jump to another branch).
      if (accepted && next.tangent.cwiseProduct(w).dot(last.tangent) < 0.5 && h > 4.0 * o.min_step) {
        accepted = false;
      }
    }
    if (!accepted) {
      ++summary.rejected_steps;
      h *= 0.5;
      summary.min_step_used = std::min(summary.min_step_used, h);
      if (h < o.min_step) {
        // At the end of the range the problem may not be defined beyond it (a parameter that
        // cannot be negative): that is the end of the branch, not a lost branch.
        const double range = o.lambda_max - o.lambda_min;
        const double near = std::isfinite(range) && range < 1e299 ? 1e-4 * range : 0.0;
        if (last.lambda - o.lambda_min <= near || o.lambda_max - last.lambda <= near) {
          summary.termination = Termination::kReachedBoundary;
          summary.message = fmt::format("stopped at the end of the range, lambda = {:.6g} (the "
                                        "problem is not solvable beyond it)",
                                        last.lambda);
          return summary;
        }
        summary.termination = Termination::kStepTooSmall;
        summary.message = fmt::format(
            "corrector failed at arclength step {:.3g} < min_step {:.3g} after lambda = {:.6g} "
            "(Newton: {}, residual {:.3g})",
            h, o.min_step, last.lambda, ToString(ns.status), ns.residual_norm);
        return summary;
      }
      continue;
    }

    // Fold between last and next?
    const double tl0 = last.tangent[m], tl1 = next.tangent[m];
    // A turning point: dlambda/ds changes sign by more than round-off (on a branch at constant
    // lambda, e.g. a conservative family in its unfolding parameter, it is zero and its sign
    // is noise).
    if (o.locate_folds && tl0 * tl1 < 0.0 &&
        std::max(std::abs(tl0), std::abs(tl1)) > o.fold_tolerance) {
      Fold fold;
      fold.after_index = static_cast<int>(summary.points.size()) - 1;
      double s_lo = 0.0, s_hi = h, f_lo = tl0, f_hi = tl1;
      Point best = std::abs(tl0) < std::abs(tl1) ? last : next;
      for (int it = 0; it < 40; ++it) {
        const double s = s_hi - f_hi * (s_hi - s_lo) / (f_hi - f_lo);
        Eigen::VectorXd zpf = z0 + s * last.tangent, zf = zpf;
        const NewtonSummary nf = corrector.Solve(&zf, zpf, last.tangent, o.newton, &chord);
        Point p;
        if (!nf.converged()) break;
        p.x = zf.head(m);
        p.lambda = zf[m];
        p.step = s;
        if (!Tangent(problem, p.x, p.lambda, last.tangent, &p.tangent, &chord)) break;
        best = p;
        const double f = p.tangent[m];
        if (std::abs(f) < o.fold_tolerance) {
          fold.located = true;
          break;
        }
        if (f * f_lo < 0.0) {
          s_hi = s;
          f_hi = f;
          f_lo *= 0.5;  // Illinois modification.
        } else {
          s_lo = s;
          f_lo = f;
          f_hi *= 0.5;
        }
        if (std::abs(s_hi - s_lo) < 1e-14 * h) {
          fold.located = std::abs(f) < 1e3 * o.fold_tolerance;
          break;
        }
      }
      fold.point = best;
      summary.folds.push_back(fold);
    }

    summary.points.push_back(next);
    const Point& added = summary.points.back();
    if (added.lambda < o.lambda_min || added.lambda > o.lambda_max) {
      summary.termination = Termination::kReachedBoundary;
      summary.message = fmt::format("left the range at lambda = {:.6g}", added.lambda);
      return summary;
    }
    if (o.accept && !o.accept(added)) {
      summary.termination = Termination::kReachedBoundary;
      summary.message = fmt::format("stopped by the caller at lambda = {:.6g}", added.lambda);
      return summary;
    }
    // The corrector's cost in Newton steps: a chord step (a residual, no Jacobian, no
    // factorisation) counts a quarter.
    const double work = ns.factorisations + 0.25 * (ns.iterations - ns.factorisations);
    if (work <= o.easy_iterations) h = std::min(o.max_step, h * o.growth);
    else if (work > 2 * o.easy_iterations) h = std::max(o.min_step, 0.7 * h);
  }
  summary.termination = Termination::kMaxPoints;
  summary.message = fmt::format("{} points reached", o.max_points);
  return summary;
}

}  // namespace lcokit::continuation
