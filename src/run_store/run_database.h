// The run database: DIR/run.sqlite, the single source of truth of one run (issue 11,
// docs/run-format.md "run.sqlite"). Every ended action is committed to it, with the
// checkpoint a resume needs, in one transaction; readers (report, status, Python) open it
// read-only while the run goes on, and a second writer on the same directory is refused by
// an operating-system lock the kernel releases when the holder dies.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace curious::experiments {

// Every failure of the run database: one line that names the file (or the run directory).
// SQLite's messages about a damaged file quote its schema's SQL, line breaks and all: they
// are folded here, once for every message.
class RunDatabaseError : public std::runtime_error {
 public:
  explicit RunDatabaseError(const std::string& what);
};

// One ended action of one agent.
struct TransitionRow {
  std::string agent{};  // the agent's name
  int n = 0;            // 1-based index of the transition within that agent
  int state = 0, action = 0, goal = 0;
  int outcome = 0;                                     // the state the action ended in
  std::string ending{};                                // how it ended: "settled", "timeout", ...
  double start_robot_s = 0.0, duration_s = 0.0;        // robot time, seconds
  double reward = 0.0;                                 // R(s,a) after the observation
  std::vector<double> start_deg{}, final_deg{};        // the agent's part's joints, degrees
  std::vector<std::pair<std::string, bool>> events{};  // event name -> it happened; unique names

  bool operator==(const TransitionRow&) const = default;
};

// The intrinsic reward of every state-action (index s*k+a) of one agent after n transitions.
struct RewardSnapshot {
  std::string agent{};
  int n = 0;  // transitions done; 0 is the start
  std::vector<double> rewards{};

  bool operator==(const RewardSnapshot&) const = default;
};

// Every joint's encoder reading at one moment of robot time: one sample of the trajectory.
struct PoseRow {
  double robot_s = 0.0;
  std::vector<double> q_deg{};  // degrees

  bool operator==(const PoseRow&) const = default;
};

// A file of the run directory written from the database (summary.json, a model, a CSV
// export, spec.yaml; derived_files.h) and its SHA-256, as written.
struct DerivedFileDigest {
  std::string name{};    // the file's name within the run directory
  std::string sha256{};  // 64 lowercase hexadecimal digits

  bool operator==(const DerivedFileDigest&) const = default;
};

// How a writer syncs a commit to the disk. `normal` (SQLite's synchronous=NORMAL in WAL
// mode): a killed process loses nothing committed, a power cut may lose the last commits
// but never corrupts the database. `full`: a power cut loses nothing committed either, at
// the price of an fsync per commit (docs/run-format.md gives both costs).
enum class RunDatabaseSync { normal, full };

// One open run.sqlite. Move-only; a moved-from object may only be destroyed or assigned to.
// For one thread at a time (its prepared statements are cached); each thread or process
// that reads opens its own.
class RunDatabase {
 public:
  using Meta = std::vector<std::pair<std::string, std::string>>;

  // Creates DIR/run.sqlite (DIR must exist; refused if the database exists) with the schema
  // of this build and `meta`, and takes the run directory's lock (DIR/run.lock, flock)
  // until this object is destroyed. A failed creation leaves no run.sqlite behind.
  static RunDatabase create(const std::string& dir, const Meta& meta,
                            RunDatabaseSync sync = RunDatabaseSync::normal);
  // Opens an existing run to continue it: takes the same lock, then checks the file is a
  // run database of a schema this build reads and passes SQLite's quick_check.
  static RunDatabase open_for_writing(const std::string& dir,
                                      RunDatabaseSync sync = RunDatabaseSync::normal);
  // Opens read-only, without the lock: a reader never blocks or disturbs a running writer.
  static RunDatabase open_for_reading(const std::string& dir);
  // Whether DIR/run.sqlite exists.
  static bool exists(const std::string& dir);
  // Whether another process holds DIR's lock: it is writing the run. Takes nothing.
  static bool in_use(const std::string& dir);

  RunDatabase(RunDatabase&&) noexcept;
  RunDatabase& operator=(RunDatabase&&) noexcept;
  RunDatabase(const RunDatabase&) = delete;
  RunDatabase& operator=(const RunDatabase&) = delete;
  ~RunDatabase();

  // The value of a meta key; throws naming the key and the file if there is none.
  std::string meta(const std::string& key) const;
  std::optional<std::string> find_meta(const std::string& key) const;
  // Every meta pair, ordered by key.
  Meta all_meta() const;
  void set_meta(const std::string& key, const std::string& value);
  // Removes a meta key, if it is there.
  void erase_meta(const std::string& key);

  // The meta key a run's end writes (exploration.h's run_exploration): "complete" when every
  // agent did what it asked for, "interrupted" when it was stopped; absent while the run
  // goes on or when its process was killed. How a study's runner tells a finished run.
  static constexpr const char* kEndedKey = "ended";

  // The digests of the derived files as they were last written, ordered by name; empty for a
  // run made before digests, or one whose files are being rewritten (a resume clears them).
  std::vector<DerivedFileDigest> derived_files() const;
  // Replaces every recorded digest with `digests` (empty: none), in one transaction.
  void set_derived_files(const std::vector<DerivedFileDigest>& digests);

  // Writes a consistent copy of this database to DIR/run.sqlite (SQLite's online backup:
  // a snapshot, even while a writer goes on). DIR must exist and hold no run database.
  void copy_to(const std::string& dir) const;

  // One transaction: the rows, the reward snapshots, the trajectory's samples since the last
  // commit, and the checkpoint, which
  // replaces the one stored (only the latest is kept; an empty `checkpoint` removes it, for
  // a robot that has none, so that a stale one never outlives the rows it belonged to).
  // Either all of it is committed or none of it: on any error (a duplicate (agent, n), a
  // full disk, ...) the transaction is rolled back, earlier commits stay intact and the
  // same object can commit again.
  void commit(const std::vector<TransitionRow>& rows, const std::vector<RewardSnapshot>& snapshots,
              const std::vector<PoseRow>& poses, const std::string& checkpoint);

  std::vector<TransitionRow> transitions() const;                                // in commit order
  std::vector<TransitionRow> transitions(const std::string& agent) const;        // ordered by n
  std::map<std::string, int> transition_counts() const;                          // per agent
  std::vector<RewardSnapshot> reward_snapshots(const std::string& agent) const;  // by n
  // Every joint at the spec's trajectory_hz of robot time (a version-1 database: its poses,
  // once a second), ordered by robot_s, then commit order.
  std::vector<PoseRow> trajectory() const;
  std::optional<std::string> checkpoint() const;  // the latest, if any
  // Wall clock (Unix seconds) of the last commit, if there was one.
  std::optional<double> last_commit_unix_s() const;
  // DIR/run.sqlite.
  const std::string& path() const;

  // The schema version this build writes and continues (PRAGMA user_version); it reads
  // version 1 too.
  static constexpr int kSchemaVersion = 2;
  // The schema version of this open database.
  int schema_version() const;
  // Every database is opened as an untrusted file (a run may come from someone else): SQLite's
  // defensive mode, trusted_schema=OFF and cell_size_check=ON (run_database.cc says why).
  //
  // SQLite's quick_check, as a continued run gets it: throws RunDatabaseError "... is corrupt
  // (quick_check: ...)". For a reader that reads only some tables (render), which would
  // otherwise not meet the damage.
  void check_integrity() const;

 private:
  struct Impl;
  explicit RunDatabase(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace curious::experiments
