// The sweep's SQLite store.
#include "lcokit/sweep/store.h"

#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/format.h>

#include <chrono>
#include <ctime>

#include "lcokit/core/error.h"
#include "lcokit/core/version.h"

namespace lcokit::sweep {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS points(
  idx INTEGER PRIMARY KEY,
  status TEXT NOT NULL CHECK(status IN ('done', 'failed', 'skipped')),
  inputs TEXT NOT NULL,
  outputs TEXT NOT NULL,
  message TEXT NOT NULL,
  seconds REAL NOT NULL,
  worker TEXT NOT NULL,
  finished_utc TEXT NOT NULL,
  lcokit_version TEXT NOT NULL,
  case_hash TEXT NOT NULL);
)sql";

nlohmann::json RequirementsJson(const std::vector<Requirement>& rs) {
  nlohmann::json a = nlohmann::json::array();
  for (const Requirement& r : rs) {
    nlohmann::json j{{"name", r.name}, {"output", r.output}, {"pass_when_empty", r.pass_when_empty}};
    j["min"] = r.min ? nlohmann::json(*r.min) : nlohmann::json(nullptr);
    j["max"] = r.max ? nlohmann::json(*r.max) : nlohmann::json(nullptr);
    a.push_back(j);
  }
  return a;
}

std::vector<Requirement> RequirementsOf(const nlohmann::json& a) {
  std::vector<Requirement> rs;
  for (const auto& j : a) {
    Requirement r;
    r.name = j.at("name");
    r.output = j.at("output");
    r.pass_when_empty = j.at("pass_when_empty");
    if (!j.at("min").is_null()) r.min = j.at("min").get<double>();
    if (!j.at("max").is_null()) r.max = j.at("max").get<double>();
    rs.push_back(r);
  }
  return rs;
}

std::string Meta(SQLite::Database& db, const std::string& key) {
  SQLite::Statement q(db, "SELECT value FROM meta WHERE key = ?");
  q.bind(1, key);
  if (!q.executeStep()) throw InputError(db.getFilename(), "not a sweep store: no " + key);
  return q.getColumn(0).getString();
}

StoreInfo ReadInfo(SQLite::Database& db) {
  StoreInfo info;
  info.name = Meta(db, "name");
  info.analysis = Meta(db, "analysis");
  info.input_names = nlohmann::json::parse(Meta(db, "input_names")).get<std::vector<std::string>>();
  info.requirements = RequirementsOf(nlohmann::json::parse(Meta(db, "requirements")));
  info.total_points = std::stoll(Meta(db, "total_points"));
  info.fingerprint = Meta(db, "fingerprint");
  info.spec_text = Meta(db, "spec_text");
  return info;
}

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void Configure(SQLite::Database& db) {
  db.exec("PRAGMA journal_mode = WAL");
  db.exec("PRAGMA synchronous = NORMAL");  // WAL: a commit survives a crash of the process.
  db.setBusyTimeout(10000);
}

}  // namespace

std::filesystem::path StorePath(const std::filesystem::path& dir) { return dir / "sweep.db"; }

SweepStore::SweepStore(std::unique_ptr<SQLite::Database> db, StoreInfo info)
    : db_(std::move(db)), info_(std::move(info)) {
  const checkpoint::Fingerprint fp = checkpoint::Fingerprint::Parse(info_.fingerprint);
  for (const auto& [name, value] : fp.entries()) {
    if (name == "case") info_.case_hash = value;
  }
}
SweepStore::SweepStore(SweepStore&&) noexcept = default;
SweepStore::~SweepStore() = default;

SweepStore SweepStore::OpenForSpec(const std::filesystem::path& dir, const SweepSpec& spec) {
  const std::filesystem::path file = StorePath(dir);
  const bool existed = std::filesystem::exists(file);
  std::unique_ptr<SQLite::Database> db;
  try {
    db = std::make_unique<SQLite::Database>(file.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    Configure(*db);
    db->exec(kSchema);
  } catch (const SQLite::Exception& e) {
    throw InputError(file.string(), fmt::format("cannot open the sweep store: {}", e.what()));
  }
  const std::string fingerprint = spec.fingerprint.Serialise();
  SQLite::Statement has(*db, "SELECT COUNT(*) FROM meta");
  has.executeStep();
  if (existed && has.getColumn(0).getInt64() > 0) {
    const StoreInfo info = ReadInfo(*db);
    if (info.fingerprint != fingerprint) {
      const std::string diff =
          spec.fingerprint.Difference(checkpoint::Fingerprint::Parse(info.fingerprint));
      throw InputError(file.string(),
                       fmt::format("holds a sweep of another spec ({}); its points are not mixed with this "
                                   "one's: use another --out, or the spec it was run with",
                                   diff.empty() ? "the spec differs" : diff));
    }
    return SweepStore(std::move(db), info);
  }
  StoreInfo info;
  info.name = spec.name;
  info.analysis = ToString(spec.analysis);
  info.input_names = spec.input_names();
  info.requirements = spec.requirements;
  info.total_points = spec.total_points();
  info.fingerprint = fingerprint;
  info.spec_text = spec.text;
  SQLite::Transaction t(*db);
  SQLite::Statement insert(*db, "INSERT INTO meta(key, value) VALUES(?, ?)");
  auto put = [&](const std::string& key, const std::string& value) {
    insert.bind(1, key);
    insert.bind(2, value);
    insert.exec();
    insert.reset();
  };
  put("name", info.name);
  put("analysis", info.analysis);
  put("input_names", nlohmann::json(info.input_names).dump());
  put("requirements", RequirementsJson(info.requirements).dump());
  put("total_points", std::to_string(info.total_points));
  put("fingerprint", info.fingerprint);
  put("spec_text", info.spec_text);
  put("lcokit_version", Version());
  put("created_utc", UtcNow());
  t.commit();
  return SweepStore(std::move(db), info);
}

SweepStore SweepStore::OpenExisting(const std::filesystem::path& dir) {
  const std::filesystem::path file = StorePath(dir);
  if (!std::filesystem::exists(file))
    throw InputError(dir.string(), "no sweep store (sweep.db) in this folder: not the --out of lco sweep");
  try {
    auto db = std::make_unique<SQLite::Database>(file.string(), SQLite::OPEN_READWRITE);
    db->setBusyTimeout(10000);
    StoreInfo info = ReadInfo(*db);
    return SweepStore(std::move(db), std::move(info));
  } catch (const SQLite::Exception& e) {
    throw InputError(file.string(), fmt::format("not a readable sweep store: {}", e.what()));
  }
}

std::vector<std::int64_t> SweepStore::Missing() const {
  std::vector<bool> done(info_.total_points, false);
  SQLite::Statement q(*db_, "SELECT idx FROM points");
  while (q.executeStep()) {
    const std::int64_t i = q.getColumn(0).getInt64();
    if (i >= 0 && i < info_.total_points) done[i] = true;
  }
  std::vector<std::int64_t> missing;
  for (std::int64_t i = 0; i < info_.total_points; ++i) {
    if (!done[i]) missing.push_back(i);
  }
  return missing;
}

std::int64_t SweepStore::Count() const {
  SQLite::Statement q(*db_, "SELECT COUNT(*) FROM points");
  q.executeStep();
  return q.getColumn(0).getInt64();
}

void SweepStore::Insert(const PointRow& row, const std::string& worker) {
  try {
    SQLite::Transaction t(*db_);
    SQLite::Statement q(*db_,
                        "INSERT INTO points(idx, status, inputs, outputs, message, seconds, worker, finished_utc, "
                        "lcokit_version, case_hash) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, static_cast<int64_t>(row.index));
    q.bind(2, ToString(row.status));
    q.bind(3, row.inputs.dump());
    q.bind(4, row.outputs.dump());
    q.bind(5, row.message);
    q.bind(6, row.seconds);
    q.bind(7, worker);
    q.bind(8, UtcNow());
    q.bind(9, std::string(Version()));
    q.bind(10, info_.case_hash);
    q.exec();
    t.commit();
  } catch (const SQLite::Exception& e) {
    throw std::runtime_error(fmt::format("{}: point {} not stored: {}", db_->getFilename(), row.index, e.what()));
  }
}

std::vector<PointRow> SweepStore::Rows() const {
  std::vector<PointRow> rows;
  SQLite::Statement q(*db_, "SELECT idx, status, inputs, outputs, message, seconds FROM points ORDER BY idx");
  while (q.executeStep()) {
    PointRow r;
    r.index = q.getColumn(0).getInt64();
    r.status = PointStatusFromString(q.getColumn(1).getString());
    r.inputs = nlohmann::json::parse(q.getColumn(2).getString());
    r.outputs = nlohmann::json::parse(q.getColumn(3).getString());
    r.message = q.getColumn(4).getString();
    r.seconds = q.getColumn(5).getDouble();
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace lcokit::sweep
