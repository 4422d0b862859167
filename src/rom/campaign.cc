#include "lcokit/rom/campaign.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "lcokit/config/setup.h"
#include "lcokit/config/toml_reading.h"
#include "lcokit/core/error.h"
#include "lcokit/rom/dataset.h"
#include "lcokit/rom/training_run.h"

namespace lcokit::rom {
namespace {

using config::toml_reading::CheckKeys;
using config::toml_reading::NumberOf;
using config::toml_reading::NumbersOf;
using config::toml_reading::TextOf;
using config::toml_reading::TextsOf;
using config::toml_reading::Where;

using Clock = std::chrono::steady_clock;

std::string RecordName(const std::string& design, double velocity, const std::string& model) {
  return fmt::format("{}_U{:g}_{}", design, velocity, model);
}

// What fixes a record's result, for its checkpoint.
checkpoint::Fingerprint FingerprintOf(const CampaignRecord& r, double duration) {
  checkpoint::Fingerprint f = config::CaseFingerprint(r.c);
  f.Add("model", r.model).Add("time_step", r.time_step).Add("duration", duration);
  const ExcitationOptions& e = r.excitation;
  f.Add("signal", ToString(e.signal)).Add("dof", ToString(e.dof)).Add("k_min", e.k_min);
  f.Add("k_max", e.k_max).Add("pitch_amplitude", e.pitch_amplitude);
  f.Add("plunge_amplitude", e.plunge_amplitude).Add("cycles", e.cycles).Add("seed", static_cast<int>(e.seed));
  f.Add("duration_asked", e.duration).Add("ramp_cycles", e.ramp_cycles);
  f.Add("chirp", e.logarithmic_chirp ? "logarithmic" : "linear");
  return f;
}

}  // namespace

CampaignPlan ParseCampaignPlan(const std::string& text, const std::filesystem::path& source) {
  const toml::table root = config::toml_reading::Parse(text, source);
  CheckKeys(root, {"campaign", "design"}, source, "");
  const toml::table* campaign = root.get_as<toml::table>("campaign");
  if (campaign == nullptr) throw InputError(Where(source, "campaign"), "required table is missing");
  CheckKeys(*campaign, {"name", "case", "set", "velocities", "models", "time_step"}, source, "campaign.");
  CampaignPlan plan;
  plan.source = source;
  plan.name = TextOf(*campaign, "name", source.stem().string(), source, "campaign.");
  const std::string case_text = TextOf(*campaign, "case", "", source, "campaign.");
  if (case_text.empty()) throw InputError(Where(source, "campaign.case"), "required key is missing (the case file)");
  plan.case_path = std::filesystem::path(case_text).is_absolute() ? std::filesystem::path(case_text)
                                                                  : source.parent_path() / case_text;
  std::vector<config::Override> overrides;
  for (const std::string& s : TextsOf(*campaign, "set", source, "campaign."))
    overrides.push_back(config::Override(s, Where(source, "campaign.set " + s.substr(0, s.find('=')))));
  const std::vector<double> velocities = NumbersOf(*campaign, "velocities", source, "campaign.");
  std::vector<std::string> models = TextsOf(*campaign, "models", source, "campaign.");
  if (models.empty()) models = {"sa"};
  const double time_step = NumberOf(*campaign, "time_step", 0.0, source, "campaign.");
  if (time_step < 0.0 || !std::isfinite(time_step))
    throw InputError(Where(source, "campaign.time_step"), fmt::format("{} s must be >= 0 (0: the coupled step)", time_step));
  const toml::array* designs = root.get_as<toml::array>("design");
  if (designs == nullptr || designs->empty())
    throw InputError(Where(source, "design"), "no [[design]]: a plan needs at least one signal design");
  std::set<std::string> names;
  for (std::size_t d = 0; d < designs->size(); ++d) {
    const toml::table* t = (*designs)[d].as_table();
    const std::string prefix = fmt::format("design[{}].", d);
    if (t == nullptr) throw InputError(Where(source, "design"), "[[design]] entries must be tables");
    CheckKeys(*t, {"name", "signal", "dof", "k_min", "k_max", "pitch_amplitude", "plunge_amplitude", "cycles",
                   "duration", "seed", "logarithmic", "role", "velocities", "models", "ramp_cycles"},
              source, prefix);
    const std::string name = TextOf(*t, "name", "", source, prefix);
    if (name.empty() || name.find_first_of("/ \\") != std::string::npos)
      throw InputError(Where(source, prefix + "name"), fmt::format("\"{}\": a design needs a name without '/' or spaces", name));
    if (!names.insert(name).second) throw InputError(Where(source, prefix + "name"), fmt::format("\"{}\" is used twice", name));
    ExcitationOptions e;
    e.signal = ParseSignalType(TextOf(*t, "signal", ToString(e.signal), source, prefix), Where(source, prefix + "signal"));
    e.dof = ParseDof(TextOf(*t, "dof", ToString(e.dof), source, prefix), Where(source, prefix + "dof"));
    e.k_min = NumberOf(*t, "k_min", e.k_min, source, prefix);
    e.k_max = NumberOf(*t, "k_max", e.k_max, source, prefix);
    e.pitch_amplitude = NumberOf(*t, "pitch_amplitude", e.pitch_amplitude, source, prefix);
    e.plunge_amplitude = NumberOf(*t, "plunge_amplitude", e.plunge_amplitude, source, prefix);
    e.cycles = NumberOf(*t, "cycles", e.cycles, source, prefix);
    e.duration = NumberOf(*t, "duration", e.duration, source, prefix);
    e.ramp_cycles = NumberOf(*t, "ramp_cycles", e.ramp_cycles, source, prefix);
    const double seed = NumberOf(*t, "seed", e.seed, source, prefix);
    if (seed < 0 || seed != std::floor(seed)) throw InputError(Where(source, prefix + "seed"), "is not a whole number >= 0");
    e.seed = static_cast<unsigned>(seed);
    if (const toml::node* n = t->get("logarithmic")) {
      if (!n->is_boolean()) throw InputError(Where(source, prefix + "logarithmic"), "is not true or false");
      e.logarithmic_chirp = n->as_boolean()->get();
    }
    const std::string role = TextOf(*t, "role", "training", source, prefix);
    if (role != "training" && role != "validation")
      throw InputError(Where(source, prefix + "role"), fmt::format("\"{}\" is not training or validation", role));
    std::vector<double> us = NumbersOf(*t, "velocities", source, prefix);
    if (us.empty()) us = velocities;
    if (us.empty()) throw InputError(Where(source, prefix + "velocities"), "no velocity (give campaign.velocities or the design's)");
    std::vector<std::string> ms = TextsOf(*t, "models", source, prefix);
    if (ms.empty()) ms = models;
    for (double u : us) {
      for (const std::string& m : ms) {
        CheckModelName(m, Where(source, prefix + "models"));
        std::vector<config::Override> o = overrides;
        o.push_back(config::Override::Number("flow.velocity", u, Where(source, prefix + "velocities")));
        CampaignRecord r;
        r.c = config::LoadCase(plan.case_path, o);
        config::RequirePositiveVelocity(r.c, "a training record");
        r.name = RecordName(name, u, m);
        r.design = name;
        r.role = role;
        r.velocity = u;
        r.model = m;
        r.excitation = e;
        r.excitation.scales = config::FlowScalesOf(r.c);
        try {
          r.excitation.Validate();
        } catch (const InputError& err) {
          std::string key = err.where();
          if (key.rfind("--", 0) == 0) key = key.substr(2);
          std::replace(key.begin(), key.end(), '-', '_');
          throw InputError(Where(source, prefix + key), err.complaint());
        }
        r.time_step = time_step > 0.0 ? time_step : config::CoupledTimeStepOf(r.c);
        plan.records.push_back(std::move(r));
      }
    }
  }
  return plan;
}

CampaignPlan LoadCampaignPlan(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in || std::filesystem::is_directory(path)) throw InputError(path.string(), "cannot read the plan");
  std::stringstream s;
  s << in.rdbuf();
  return ParseCampaignPlan(s.str(), path);
}

CampaignSummary RunCampaign(const CampaignPlan& plan, const CampaignOptions& o) {
  const auto start = Clock::now();
  const int n = static_cast<int>(plan.records.size());
  CampaignSummary out;
  out.records.resize(n);
  const int jobs = std::max(1, std::min(o.jobs, n));
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  const int threads = std::max(1, cores / jobs);
  std::vector<double> fraction(n, 0.0);
  std::mutex mutex;
  auto report = [&](int i, double f, const std::string& detail) {
    std::lock_guard<std::mutex> lock(mutex);
    fraction[i] = f;
    double sum = 0.0;
    for (double x : fraction) sum += x;
    if (o.progress) o.progress(sum / n, plan.records[i].name + ": " + detail);
  };
  auto say = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    if (o.log) o.log(line);
  };
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i = next++; i < n; i = next++) {
      const CampaignRecord& r = plan.records[i];
      CampaignRecordResult& res = out.records[i];
      res.name = r.name;
      res.design = r.design;
      res.role = r.role;
      res.model = r.model;
      res.velocity = r.velocity;
      res.dir = o.out / "records" / r.name;
      const auto t0 = Clock::now();
      try {
        if (IsDataset(res.dir)) {
          const Dataset d = ReadDataset(res.dir);
          res.status = "skipped";
          res.message = "finished before";
          res.samples = static_cast<int>(d.record.size());
          res.record_seconds = d.manifest.wall_seconds;
          report(i, 1.0, "finished before");
          continue;
        }
        const auto design = DesignExcitation(r.excitation);
        TrainingRunOptions t;
        t.model = r.model;
        t.motion = design;
        t.duration = design->duration();
        t.dt = r.time_step;
        t.signal = design->Description();
        t.checkpoint = res.dir / "checkpoint.bin";
        t.fingerprint = FingerprintOf(r, t.duration);
        t.resume = std::filesystem::exists(t.checkpoint);
        t.threads = threads;
        t.progress = [&, i](double f, const std::string& detail) { report(i, f, detail); };
        t.log = [&, i](const std::string& line) { say(plan.records[i].name + ": " + line); };
        t.stop_after = o.stop_after;
        std::filesystem::create_directories(res.dir);
        const TrainingRunSummary s = RunTrainingRecord(r.c, t);
        if (s.status != TrainingRunSummary::Status::kComplete) {
          res.status = "diverged";
          res.message = s.message;
        } else {
          DatasetManifest m = s.manifest;
          m.signal["role"] = r.role;
          m.signal["design"] = r.design;
          WriteDataset(res.dir, m, s.record);
          std::error_code ignored;
          std::filesystem::remove(t.checkpoint, ignored);
          res.status = t.resume ? "resumed" : "complete";
          res.samples = static_cast<int>(s.record.size());
          res.record_seconds = s.seconds;
        }
      } catch (const std::exception& e) {  // InputError of a record (a stale checkpoint, ...).
        res.status = "failed";
        res.message = e.what();
      }
      res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      report(i, 1.0, res.status);
      say(fmt::format("{}: {}{}", r.name, res.status, res.message.empty() ? "" : " (" + res.message + ")"));
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  for (const auto& r : out.records) (r.status == "failed" || r.status == "diverged" ? out.failed : out.complete) += 1;
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace lcokit::rom
