// The transactional result store of a sweep: DIR/sweep.db, SQLite in WAL mode.
//   meta(key, value): the spec's fingerprint and text, its name, analysis, input names,
//     requirements and point count (what `lco sweep export|status` need without the spec).
//   points(idx PRIMARY KEY, status, inputs, outputs, message, seconds, worker, finished_utc,
//     lcokit_version, case_hash): one row per finished point, inputs and outputs as JSON.
// Each point is committed in its own transaction, and written once (a second row for an index is
// refused by the primary key): a killed sweep loses at most the points in flight, and a resumed
// one computes exactly the points without a row. One process writes (the thread pool's, or MPI
// rank 0); the store is opened by one sweep at a time (the output folder's lock).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lcokit/sweep/point.h"
#include "lcokit/sweep/spec.h"

namespace SQLite {
class Database;
}

namespace lcokit::sweep {

struct StoreInfo {
  std::string name, analysis;
  std::vector<std::string> input_names;
  std::vector<Requirement> requirements;
  std::int64_t total_points = 0;
  std::string fingerprint;  // checkpoint::Fingerprint::Serialise() of the spec.
  std::string case_hash;    // Its "case" entry (the base case's checksum), written with each row.
  std::string spec_text;
};

class SweepStore {
 public:
  // DIR/sweep.db for `spec`: created, or opened if it exists. A store of another spec (another
  // text, case, lcokit version or referenced file) is an InputError naming what differs.
  static SweepStore OpenForSpec(const std::filesystem::path& dir, const SweepSpec& spec);
  // An existing store (export, status); InputError if DIR has none.
  static SweepStore OpenExisting(const std::filesystem::path& dir);
  SweepStore(SweepStore&&) noexcept;
  ~SweepStore();

  const StoreInfo& info() const { return info_; }
  // The indices in [0, total) without a row, ascending.
  std::vector<std::int64_t> Missing() const;
  std::int64_t Count() const;
  // One transaction. Throws std::runtime_error if the index already has a row.
  void Insert(const PointRow& row, const std::string& worker);
  std::vector<PointRow> Rows() const;  // By index.

 private:
  SweepStore(std::unique_ptr<SQLite::Database> db, StoreInfo info);
  std::unique_ptr<SQLite::Database> db_;
  StoreInfo info_;
};

std::filesystem::path StorePath(const std::filesystem::path& dir);  // DIR/sweep.db

}  // namespace lcokit::sweep
