#include "lcokit/march/coupled_run.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <sstream>

#include "lcokit/core/checkpoint_io.h"
#include "lcokit/core/error.h"

namespace lcokit::march {
namespace {

constexpr char kKind[] = "lco couple";

template <typename F>
void ForEachTable(History* h, CouplingLog* log, F&& f) {
  for (auto* v : {&h->t, &h->h, &h->alpha, &h->hdot, &h->alphadot, &h->hddot, &h->alphaddot,
                  &h->lift, &h->moment, &log->first_residual, &log->residual, &log->cl, &log->cd,
                  &log->cm})
    f(v);
  for (auto* v : {&log->subiterations, &log->inner_iterations, &log->converged,
                  &log->inner_converged})
    f(v);
}

void Record(History* h, double t, const coupling::InterfaceMotion& m,
            const coupling::InterfaceLoads& f) {
  h->t.push_back(t);
  h->h.push_back(m.h);
  h->alpha.push_back(m.alpha);
  h->hdot.push_back(m.hdot);
  h->alphadot.push_back(m.alphadot);
  h->hddot.push_back(m.hddot);
  h->alphaddot.push_back(m.alphaddot);
  h->lift.push_back(f.lift);
  h->moment.push_back(f.moment);
}

}  // namespace

void CouplingLog::Add(const coupling::CoupledStepRecord& r) {
  subiterations.push_back(r.subiterations);
  inner_iterations.push_back(r.inner_iterations);
  converged.push_back(r.converged ? 1 : 0);
  inner_converged.push_back(r.inner_converged ? 1 : 0);
  first_residual.push_back(r.first_residual);
  residual.push_back(r.residual);
  cl.push_back(r.flow.cl);
  cd.push_back(r.flow.cd);
  cm.push_back(r.flow.cm);
}

void CheckResumable(const CoupledRunOptions& o) {
  if (!o.resume) return;
  if (!std::filesystem::exists(o.checkpoint))
    throw InputError("--resume", fmt::format("no checkpoint {} to resume from", o.checkpoint.string()));
  checkpoint::ReadCheckpoint(o.checkpoint, kKind, o.fingerprint);
}

CoupledRunSummary RunCoupled(const structure::NataStructure& structure,
                             std::unique_ptr<coupling::FlowModule> flow,
                             const CoupledRunOptions& o) {
  o.coupling.Validate();
  const double dt = o.coupling.dt;
  coupling::PartitionedCoupling run(coupling::StructureStepper(structure), std::move(flow),
                                    o.coupling);
  CoupledRunSummary out;
  History& history = out.result.history;
  CouplingLog& log = out.log;
  if (o.resume) {
    const std::string where = o.checkpoint.string();
    std::istringstream in(checkpoint::ReadCheckpoint(o.checkpoint, kKind, o.fingerprint),
                          std::ios::binary);
    run.Resume(o.y0, in, where);
    ForEachTable(&history, &log, [&](auto* v) { checkpoint::GetVector(in, v, where); });
    if (history.size() != static_cast<size_t>(run.step()) + 1 || log.size() + 1 != history.size())
      throw InputError(where, "checkpoint tables do not match its step");
    out.resumed_at_step = run.step() + 1;
    out.already_finished = run.step() >= o.steps;
    if (o.log)
      o.log(out.already_finished
                ? fmt::format("{}: the run had finished ({} steps): its results are written again "
                              "from the checkpoint",
                              kKind, o.steps)
                : fmt::format("{}: resuming at step {} of {} (t = {:.4g} s)", kKind,
                              run.step() + 1, o.steps, run.time()));
  } else {
    const coupling::FlowSolveRecord r0 = run.Initialise(o.y0);
    out.initial_message = r0.message;
    if (o.log && !r0.message.empty())
      o.log(fmt::format("{}: settled flow at the release: {}", kKind, r0.message));
    if (r0.diverged) {
      out.initial_diverged = true;
      if (o.log) o.log(fmt::format("{}: the initial flow diverged: {}", kKind, r0.message));
      return out;
    }
    Record(&history, 0.0, run.structure().motion(), run.structure().loads());
  }
  auto save = [&](bool partial) {
    if (partial && o.on_checkpoint) o.on_checkpoint(history, log);
    std::ostringstream cp(std::ios::binary);
    run.Save(cp);
    ForEachTable(&history, &log, [&](auto* v) { checkpoint::PutVector(cp, *v); });
    checkpoint::WriteCheckpoint(o.checkpoint, kKind, o.fingerprint, cp.str());
  };
  // Every checkpoint_every steps, but at most once per 5 s of wall time after the first: the
  // files hold the whole record, and rewriting it every few milliseconds (an analytic flow)
  // would cost more than the run; and at least every 60 s.
  checkpoint::Schedule schedule(o.checkpoint_every, 5.0, 60.0);
  bool diverged = false;
  std::string divergence;
  const auto wall_start = std::chrono::steady_clock::now();
  // A run that had ended early (stop_when) and is resumed from its last checkpoint has finished.
  const bool stopped_before = o.resume && o.stop_when && run.step() > o.prescribed_steps && o.stop_when(history);
  if (stopped_before) out.already_finished = true;
  for (int n = run.step() + 1; !stopped_before && n <= o.steps; ++n) {
    const bool prescribed = n <= o.prescribed_steps && o.prescribed;
    const coupling::CoupledStepRecord r = prescribed ? run.AdvancePrescribed(o.prescribed(n * dt)) : run.Advance();
    out.flow_seconds += r.flow_seconds;
    out.grid_seconds += r.grid_seconds;
    out.structure_seconds += r.structure_seconds;
    if (r.diverged) {
      diverged = true;
      divergence = r.message;
      break;
    }
    Record(&history, n * dt, run.structure().motion(), run.structure().loads());
    log.Add(r);
    if (o.progress)
      o.progress(static_cast<double>(n) / o.steps,
                 fmt::format("t {:.3f} s, alpha {:+.4f} rad, {} sub-it., residual {:.1e}", n * dt,
                             history.alpha.back(), r.subiterations, r.residual));
    if (!o.checkpoint.empty() && n < o.steps && schedule.Due(n, false)) {
      save(true);
      schedule.Saved();
    }
    if (n == o.stop_after) std::_Exit(3);  // As a kill would: no flushing, no final files.
    if (o.stop_when && n > o.prescribed_steps && o.stop_when(history)) break;
  }
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (!o.checkpoint.empty()) save(false);

  // The analysis of lco simulate, from the history as recorded.
  SimulationResult& result = out.result;
  result.lco = AnalyzeLco(history, diverged);
  if (diverged) result.lco.message = divergence;
  result.integration.termination = diverged ? Termination::kDiverged : Termination::kCompleted;
  result.integration.message = diverged ? divergence : "completed";
  result.integration.t_final = history.t.back();
  result.integration.steps = static_cast<long>(log.size());
  result.integration.wall_seconds = out.wall_seconds;
  for (size_t k = 0; k < log.size(); ++k) {
    out.subiterations_total += log.subiterations[k];
    out.subiterations_max = std::max(out.subiterations_max, log.subiterations[k]);
    out.steps_not_converged += log.converged[k] ? 0 : 1;
    out.inner_total += log.inner_iterations[k];
    out.steps_inner_not_converged += log.inner_converged[k] ? 0 : 1;
    out.residual_max = std::max(out.residual_max, log.residual[k]);
  }
  return out;
}

}  // namespace lcokit::march
