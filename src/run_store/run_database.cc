#include "run_store/run_database.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>
#include <unordered_map>

#include "common/json_file.h"

namespace curious::experiments {
namespace fs = std::filesystem;

namespace {

// 'CURI' in PRAGMA application_id: what tells our files from other SQLite databases.
constexpr int kApplicationId = 0x43555249;

// Schema version 2 (1 had a table `poses`, once a second, where 2 has `trajectory`, at the
// spec's trajectory_hz). Vectors of doubles (joint angles, reward snapshots) are BLOBs of
// little-endian IEEE-754 doubles, 8 bytes each, rather than JSON text: they round-trip
// bit for bit (a resumed run must give identical rows, and NaN, infinities and -0 survive),
// cost no formatting or parsing on the commit path, and a reward snapshot of 1296 values
// takes 10 KB rather than about 25. Python reads them with numpy.frombuffer(b, '<f8') or
// struct.unpack. The events of a transition are few named flags, so they are JSON text
// ({"name": true, ...}, in the order given), readable as they are and by SQLite's json_*.
// Not STRICT tables, so that SQLite older than 3.37 (on the machine a run is copied to)
// still reads the file.
// The derived files' digests, added to schema version 2 without a new version: a database
// without the table (made before it) is read as one whose files have no digests, an older
// build reads a database with it, and a writer of this build adds it when a run ends.
constexpr const char* kDerivedFilesTable =
    "CREATE TABLE IF NOT EXISTS derived_files ("
    "name TEXT PRIMARY KEY NOT NULL, sha256 TEXT NOT NULL)";

constexpr const char* kSchema = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);
CREATE TABLE transitions (
  agent         TEXT NOT NULL,
  n             INTEGER NOT NULL CHECK (n >= 1),
  state         INTEGER NOT NULL,
  action        INTEGER NOT NULL,
  goal          INTEGER NOT NULL,
  outcome       INTEGER NOT NULL,
  ending        TEXT NOT NULL,
  start_robot_s REAL NOT NULL,
  duration_s    REAL NOT NULL,
  reward        REAL NOT NULL,
  start_deg     BLOB NOT NULL,
  final_deg     BLOB NOT NULL,
  events        TEXT NOT NULL,
  PRIMARY KEY (agent, n)
);
CREATE TABLE rewards (
  agent   TEXT NOT NULL,
  n       INTEGER NOT NULL CHECK (n >= 0),
  rewards BLOB NOT NULL,
  PRIMARY KEY (agent, n)
);
CREATE TABLE trajectory (
  robot_s REAL NOT NULL,
  q_deg   BLOB NOT NULL
);
CREATE TABLE checkpoints (
  id   INTEGER PRIMARY KEY CHECK (id = 1),
  data BLOB NOT NULL
);
CREATE TABLE progress (
  id                 INTEGER PRIMARY KEY CHECK (id = 1),
  commits            INTEGER NOT NULL,
  last_commit_unix_s REAL NOT NULL
);
)sql";

constexpr const char* kTables[] = {"meta",       "transitions", "rewards",
                                   "trajectory", "checkpoints", "progress"};
// Version 1 is still read, its once-a-second poses as the trajectory; it is not continued,
// since a resumed run would mix two rates in one table.
constexpr int kOldestReadableVersion = 1;

const char* trajectory_table(int version) { return version == 1 ? "poses" : "trajectory"; }

std::string encode_doubles(const std::vector<double>& values) {
  std::string bytes(values.size() * 8, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(values[i]);
    for (int k = 0; k < 8; ++k) bytes[i * 8 + k] = static_cast<char>((bits >> (8 * k)) & 0xff);
  }
  return bytes;
}

std::string encode_events(const std::vector<std::pair<std::string, bool>>& events,
                          const std::string& where) {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (const auto& [name, happened] : events) {
    if (object.contains(name)) throw RunDatabaseError(where + ": event '" + name + "' twice");
    object[name] = happened;
  }
  return object.dump();
}

int lock_holder_pid(int fd) {
  char text[32] = {};
  const ssize_t got = pread(fd, text, sizeof text - 1, 0);
  if (got <= 0) return 0;
  return std::atoi(text);
}

// Takes DIR/run.lock with flock: per open file description, so a second open in the same
// process conflicts too, and released by the kernel when the holder dies however it dies.
// The holder's pid is written into the file so that the refusal can name it. O_CLOEXEC: a
// program the writer starts (a figure script) does not inherit the lock.
int take_lock(const std::string& dir) {
  const std::string lock_path = (fs::path(dir) / "run.lock").string();
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw RunDatabaseError("cannot open lock file '" + lock_path + "': " + std::strerror(errno));
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const int pid = error == EWOULDBLOCK ? lock_holder_pid(fd) : 0;
    ::close(fd);
    if (error == EWOULDBLOCK) {
      throw RunDatabaseError("run directory '" + dir + "' is in use by another process" +
                             (pid > 0 ? " (pid " + std::to_string(pid) + ")" : ""));
    }
    throw RunDatabaseError("cannot lock '" + lock_path + "': " + std::strerror(error));
  }
  // The pid is only for the message: the lock works without it.
  const std::string pid = std::to_string(getpid()) + "\n";
  [[maybe_unused]] const bool written =
      ftruncate(fd, 0) == 0 && pwrite(fd, pid.data(), pid.size(), 0) > 0;
  return fd;
}

std::string database_path(const std::string& dir) {
  return (fs::path(dir) / "run.sqlite").string();
}

struct StatementDeleter {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using StatementPtr = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

struct RunDatabase::Impl {
  std::string dir, path;
  sqlite3* db = nullptr;
  int lock_fd = -1;
  bool read_only = false;
  int version = RunDatabase::kSchemaVersion;
  bool committing = false;      // within commit(): disk errors are reported as such
  std::size_t commit_rows = 0;  // the transitions of the commit, for its error message
  std::unordered_map<std::string, StatementPtr> statements;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    statements.clear();  // finalized before the connection closes
    if (db != nullptr) sqlite3_close_v2(db);
    if (lock_fd >= 0) ::close(lock_fd);  // the lock goes after the database is closed
  }

  // A statement of a commit failed with `rc`: a full disk says so (commit_error), anything
  // else names what was being written.
  [[noreturn]] void fail(int rc, const std::string& what) const {
    const int primary = rc & 0xff;
    if (committing && (primary == SQLITE_FULL || primary == SQLITE_IOERR)) {
      throw RunDatabaseError(commit_error(rc));
    }
    throw RunDatabaseError("run database '" + path + "': " + what + ": " + sqlite3_errmsg(db));
  }

  // The errors that say the file itself is not what it should be, with their own words.
  [[noreturn]] void fail_open(int rc, const std::string& what) const {
    const int primary = rc & 0xff;
    const std::string message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    if (primary == SQLITE_NOTADB) {
      throw RunDatabaseError("run database '" + path + "' is not a SQLite database (" + message +
                             ")");
    }
    if (primary == SQLITE_CORRUPT) {
      throw RunDatabaseError("run database '" + path + "' is corrupt (" + message + ")");
    }
    throw RunDatabaseError("run database '" + path + "': " + what + ": " + message);
  }

  void exec(const char* sql, const std::string& what) {
    const int rc = sqlite3_exec(db, sql, nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) fail_open(rc, what);
  }

  // A cached prepared statement, reset and unbound, ready to bind and step.
  sqlite3_stmt* statement(const char* sql) {
    auto found = statements.find(sql);
    if (found == statements.end()) {
      sqlite3_stmt* prepared = nullptr;
      const int rc = sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &prepared, nullptr);
      if (rc != SQLITE_OK) fail_open(rc, "cannot prepare a statement");
      found = statements.emplace(sql, StatementPtr(prepared)).first;
    }
    sqlite3_stmt* s = found->second.get();
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    return s;
  }

  // Reads the single integer a pragma returns.
  int pragma_int(const char* sql) {
    sqlite3_stmt* s = statement(sql);
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) fail_open(rc, std::string("cannot read ") + sql);
    const int value = sqlite3_column_int(s, 0);
    sqlite3_reset(s);
    return value;
  }

  void open(int flags) {
    const int rc = sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_EXRESCODE, nullptr);
    if (rc != SQLITE_OK) fail_open(rc, "cannot open");
    sqlite3_busy_timeout(db, 5000);
    defend();
  }

  // A run database may come from someone else (a colleague, a cluster): it is read as an
  // untrusted file, before anything of its schema is used (SQLite 3.40's
  // "defense against dark arts" settings, all there since 3.31).
  void defend() {
    // No direct writes to the schema or the pages (writable_schema, PRAGMA
    // journal_mode=OFF tricks): a statement of ours can never be made to damage the file.
    if (sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr) != SQLITE_OK) {
      fail_open(sqlite3_errcode(db), "cannot turn on SQLite's defensive mode");
    }
    // A view or trigger the file brings may call only functions marked innocuous: a planted
    // trigger cannot run load_extension, fts3_tokenizer or anything with side effects when
    // our inserts or reads fire it.
    exec("PRAGMA trusted_schema = OFF", "cannot distrust its schema");
    // A page whose cells overlap or run past its end is reported as corruption when it is
    // read, rather than read out of bounds.
    exec("PRAGMA cell_size_check = ON", "cannot turn on cell size checks");
  }

  // That the file is a run database of the schema this build reads.
  void check() {
    // The first read of the file is where SQLite finds it is not a database at all.
    const int application_id = pragma_int("PRAGMA application_id");
    const int version = pragma_int("PRAGMA user_version");
    if (application_id != kApplicationId) {
      throw RunDatabaseError("run database '" + path + "' is not a curious run database");
    }
    if (version > kSchemaVersion) {
      throw RunDatabaseError("run database '" + path + "' has schema version " +
                             std::to_string(version) + "; this build reads version " +
                             std::to_string(kSchemaVersion));
    }
    if (version < kOldestReadableVersion) {
      throw RunDatabaseError("run database '" + path +
                             "' is not a curious run database (schema version " +
                             std::to_string(version) + ")");
    }
    this->version = version;
    sqlite3_stmt* s =
        statement("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?");
    for (const char* listed : kTables) {
      const char* table =
          std::string_view(listed) == "trajectory" ? trajectory_table(version) : listed;
      sqlite3_reset(s);
      sqlite3_bind_text(s, 1, table, -1, SQLITE_STATIC);
      const int rc = sqlite3_step(s);
      if (rc != SQLITE_ROW) fail_open(rc, "cannot read its schema");
      const bool present = sqlite3_column_int(s, 0) == 1;
      sqlite3_reset(s);
      if (!present) {
        throw RunDatabaseError("run database '" + path +
                               "' is not a curious run database (no table " + table + ")");
      }
    }
    // The schema has no triggers or views. One in a file from elsewhere would run this
    // build's writes through someone else's SQL (a trigger may delete committed rows on
    // every insert), which the defensive settings above do not forbid.
    sqlite3_stmt* planted =
        statement("SELECT type, name FROM sqlite_schema WHERE type IN ('trigger', 'view') LIMIT 1");
    const int rc = sqlite3_step(planted);
    if (rc == SQLITE_ROW) {
      const std::string what = column_text(planted, 0) + " '" + column_text(planted, 1) + "'";
      sqlite3_reset(planted);
      throw RunDatabaseError("run database '" + path + "' holds a " + what +
                             ", which no curious run database has; it is refused");
    }
    if (rc != SQLITE_DONE) fail_open(rc, "cannot read its schema");
    sqlite3_reset(planted);
  }

  bool has_table(const char* table) {
    sqlite3_stmt* s =
        statement("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?");
    sqlite3_bind_text(s, 1, table, -1, SQLITE_STATIC);
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) fail_open(rc, "cannot read its schema");
    const bool present = sqlite3_column_int(s, 0) == 1;
    sqlite3_reset(s);
    return present;
  }

  void quick_check() {
    sqlite3_stmt* s = statement("PRAGMA quick_check(1)");
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) fail_open(rc, "cannot check it");
    std::string result = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_reset(s);
    if (result != "ok") {
      std::replace(result.begin(), result.end(), '\n', ' ');
      throw RunDatabaseError("run database '" + path + "' is corrupt (quick_check: " + result +
                             ")");
    }
  }

  void configure_writer(RunDatabaseSync sync) {
    sqlite3_stmt* s = statement("PRAGMA journal_mode = WAL");
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) fail_open(rc, "cannot set WAL mode");
    const std::string mode = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_reset(s);
    if (mode != "wal") {
      throw RunDatabaseError("run database '" + path + "': cannot set WAL mode (journal mode " +
                             mode + ")");
    }
    exec(
        sync == RunDatabaseSync::full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL",
        "cannot set synchronous");
  }

  void require_writable(const char* what) const {
    if (read_only) {
      throw RunDatabaseError("run database '" + path + "' is open for reading only; cannot " +
                             what);
    }
  }

  void step_done(sqlite3_stmt* s, const std::string& what) {
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_DONE) fail(rc, what);
  }

  void bind_blob(sqlite3_stmt* s, int index, const std::string& bytes) {
    // A zero-length blob, not NULL: sqlite3_bind_blob of no bytes would bind NULL.
    if (bytes.empty()) {
      sqlite3_bind_zeroblob(s, index, 0);
    } else {
      sqlite3_bind_blob(s, index, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
    }
  }

  void bind_text(sqlite3_stmt* s, int index, const std::string& text) {
    sqlite3_bind_text(s, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  }

  std::string column_bytes(sqlite3_stmt* s, int column) const {
    const int size = sqlite3_column_bytes(s, column);
    const void* data = sqlite3_column_blob(s, column);
    return size > 0 && data != nullptr ? std::string(static_cast<const char*>(data), size)
                                       : std::string();
  }

  std::string column_text(sqlite3_stmt* s, int column) const {
    const unsigned char* text = sqlite3_column_text(s, column);
    return text != nullptr
               ? std::string(reinterpret_cast<const char*>(text), sqlite3_column_bytes(s, column))
               : std::string();
  }

  std::vector<double> column_doubles(sqlite3_stmt* s, int column, const char* name) const {
    const std::string bytes = column_bytes(s, column);
    if (bytes.size() % 8 != 0) {
      throw RunDatabaseError("run database '" + path + "' is corrupt (" + name + " holds " +
                             std::to_string(bytes.size()) + " bytes, not a multiple of 8)");
    }
    std::vector<double> values(bytes.size() / 8);
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::uint64_t bits = 0;
      for (int k = 0; k < 8; ++k) {
        bits |= std::uint64_t{static_cast<unsigned char>(bytes[i * 8 + k])} << (8 * k);
      }
      values[i] = std::bit_cast<double>(bits);
    }
    return values;
  }

  std::vector<std::pair<std::string, bool>> column_events(sqlite3_stmt* s, int column) const {
    std::vector<std::pair<std::string, bool>> events;
    const nlohmann::ordered_json object =
        nlohmann::ordered_json::parse(column_text(s, column), nullptr, false);
    if (!object.is_object()) {
      throw RunDatabaseError("run database '" + path +
                             "' is corrupt (a transition's events are not a JSON object)");
    }
    for (const auto& [name, happened] : object.items()) {
      if (!happened.is_boolean()) {
        throw RunDatabaseError("run database '" + path + "' is corrupt (event '" + name +
                               "' is not true or false)");
      }
      events.emplace_back(name, happened.get<bool>());
    }
    return events;
  }

  TransitionRow read_transition(sqlite3_stmt* s) const {
    TransitionRow row;
    row.agent = column_text(s, 0);
    row.n = sqlite3_column_int(s, 1);
    row.state = sqlite3_column_int(s, 2);
    row.action = sqlite3_column_int(s, 3);
    row.goal = sqlite3_column_int(s, 4);
    row.outcome = sqlite3_column_int(s, 5);
    row.ending = column_text(s, 6);
    row.start_robot_s = sqlite3_column_double(s, 7);
    row.duration_s = sqlite3_column_double(s, 8);
    row.reward = sqlite3_column_double(s, 9);
    row.start_deg = column_doubles(s, 10, "start_deg");
    row.final_deg = column_doubles(s, 11, "final_deg");
    row.events = column_events(s, 12);
    return row;
  }

  // Steps a query to its end, calling `on_row` for each row.
  template <typename OnRow>
  void for_each_row(sqlite3_stmt* s, const char* what, OnRow on_row) {
    // Reset however this ends, which ends the statement's read transaction: a reader never
    // holds back the writer's checkpoints for longer than one query.
    struct Reset {
      sqlite3_stmt* s;
      ~Reset() { sqlite3_reset(s); }
    } reset{s};
    for (;;) {
      const int rc = sqlite3_step(s);
      if (rc == SQLITE_DONE) break;
      if (rc != SQLITE_ROW) fail_open(rc, std::string("cannot read ") + what);
      on_row(s);
    }
  }

  std::vector<TransitionRow> read_transitions(sqlite3_stmt* s) {
    std::vector<TransitionRow> rows;
    for_each_row(s, "transitions", [&](sqlite3_stmt* r) { rows.push_back(read_transition(r)); });
    return rows;
  }

  void insert_rows(const std::vector<TransitionRow>& rows) {
    sqlite3_stmt* s = statement(
        "INSERT INTO transitions (agent, n, state, action, goal, outcome, ending, start_robot_s, "
        "duration_s, reward, start_deg, final_deg, events) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const TransitionRow& row : rows) {
      const std::string which = "transition " + row.agent + " #" + std::to_string(row.n);
      sqlite3_reset(s);
      bind_text(s, 1, row.agent);
      sqlite3_bind_int(s, 2, row.n);
      sqlite3_bind_int(s, 3, row.state);
      sqlite3_bind_int(s, 4, row.action);
      sqlite3_bind_int(s, 5, row.goal);
      sqlite3_bind_int(s, 6, row.outcome);
      bind_text(s, 7, row.ending);
      sqlite3_bind_double(s, 8, row.start_robot_s);
      sqlite3_bind_double(s, 9, row.duration_s);
      sqlite3_bind_double(s, 10, row.reward);
      bind_blob(s, 11, encode_doubles(row.start_deg));
      bind_blob(s, 12, encode_doubles(row.final_deg));
      bind_text(s, 13, encode_events(row.events, "run database '" + path + "': " + which));
      const int rc = sqlite3_step(s);
      if (rc == SQLITE_CONSTRAINT_PRIMARYKEY) {
        throw RunDatabaseError("run database '" + path + "': " + which +
                               " is already stored (duplicate agent and n); nothing committed");
      }
      if (rc != SQLITE_DONE) fail(rc, which);
    }
  }

  void insert_snapshots(const std::vector<RewardSnapshot>& snapshots) {
    sqlite3_stmt* s = statement("INSERT INTO rewards (agent, n, rewards) VALUES (?, ?, ?)");
    for (const RewardSnapshot& snapshot : snapshots) {
      const std::string which =
          "reward snapshot " + snapshot.agent + " #" + std::to_string(snapshot.n);
      sqlite3_reset(s);
      bind_text(s, 1, snapshot.agent);
      sqlite3_bind_int(s, 2, snapshot.n);
      bind_blob(s, 3, encode_doubles(snapshot.rewards));
      const int rc = sqlite3_step(s);
      if (rc == SQLITE_CONSTRAINT_PRIMARYKEY) {
        throw RunDatabaseError("run database '" + path + "': " + which +
                               " is already stored (duplicate agent and n); nothing committed");
      }
      if (rc != SQLITE_DONE) fail(rc, which);
    }
  }

  void insert_poses(const std::vector<PoseRow>& poses) {
    sqlite3_stmt* s = statement("INSERT INTO trajectory (robot_s, q_deg) VALUES (?, ?)");
    for (const PoseRow& pose : poses) {
      sqlite3_reset(s);
      sqlite3_bind_double(s, 1, pose.robot_s);
      bind_blob(s, 2, encode_doubles(pose.q_deg));
      step_done(s, "pose at " + std::to_string(pose.robot_s) + " s");
    }
  }

  void store_checkpoint(const std::string& checkpoint) {
    if (checkpoint.empty()) {
      step_done(statement("DELETE FROM checkpoints"), "checkpoint");
      return;
    }
    sqlite3_stmt* s = statement(
        "INSERT INTO checkpoints (id, data) VALUES (1, ?) "
        "ON CONFLICT (id) DO UPDATE SET data = excluded.data");
    bind_blob(s, 1, checkpoint);
    step_done(s, "checkpoint");
  }

  void store_progress() {
    sqlite3_stmt* s = statement(
        "INSERT INTO progress (id, commits, last_commit_unix_s) VALUES (1, 1, ?) "
        "ON CONFLICT (id) DO UPDATE SET commits = commits + 1, "
        "last_commit_unix_s = excluded.last_commit_unix_s");
    sqlite3_bind_double(s, 1, unix_now_s());
    step_done(s, "progress");
  }

  // The system error behind an SQLITE_IOERR. sqlite3_system_errno() reads errno after the
  // fact, which later system calls may have changed, so first ask the WAL and the database
  // file for the error of their last failed write (SQLITE_FCNTL_LAST_ERRNO).
  int io_errno() const {
    sqlite3_file* wal = nullptr;
    int error = 0;
    if (sqlite3_file_control(db, "main", SQLITE_FCNTL_JOURNAL_POINTER, &wal) == SQLITE_OK &&
        wal != nullptr && wal->pMethods != nullptr &&
        wal->pMethods->xFileControl(wal, SQLITE_FCNTL_LAST_ERRNO, &error) == SQLITE_OK &&
        error != 0) {
      return error;
    }
    if (sqlite3_file_control(db, "main", SQLITE_FCNTL_LAST_ERRNO, &error) == SQLITE_OK &&
        error != 0) {
      return error;
    }
    return sqlite3_system_errno(db);
  }

  // Whether a write failed because a file reached the process's file-size limit: one of
  // the database's files is within a page or two of it (the -shm file, which SQLite grows
  // through mmap, records no error of its own).
  bool at_file_size_limit() const {
    rlimit limit{};
    if (getrlimit(RLIMIT_FSIZE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return false;
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::error_code error;
      const auto size = fs::file_size(path + suffix, error);
      if (!error && size + 65536 >= limit.rlim_cur) return true;
    }
    return false;
  }

  // Whether the run directory's file system has (almost) no space left.
  bool file_system_full() const {
    struct statvfs stats {};
    if (statvfs(dir.c_str(), &stats) != 0) return false;
    return static_cast<unsigned long long>(stats.f_bavail) * stats.f_frsize < 1024 * 1024;
  }

  // What a failed commit says: a full disk (SQLITE_FULL, or an I/O error from a full disk,
  // a quota or a file-size limit) in those words, anything else as SQLite says it.
  std::string commit_error(int rc) const {
    const int primary = rc & 0xff;
    int error = primary == SQLITE_IOERR ? io_errno() : 0;
    bool full = primary == SQLITE_FULL;
    if (primary == SQLITE_IOERR) {
      if (error == ENOSPC || error == EFBIG || error == EDQUOT) {
        full = true;
      } else if (at_file_size_limit()) {
        full = true;
        error = EFBIG;
      } else if (file_system_full()) {
        full = true;
        error = ENOSPC;
      }
    }
    std::string message = "run database '" + path + "': ";
    message += full ? "disk full" : "error";
    message += " while committing " + std::to_string(commit_rows) +
               " transition(s): " + sqlite3_errmsg(db);
    if (error != 0) message += std::string(" (") + std::strerror(error) + ")";
    return message + "; nothing of this commit was stored";
  }

  void rollback() {
    for (auto& [sql, s] : statements) sqlite3_reset(s.get());  // nothing left running
    if (sqlite3_get_autocommit(db) == 0) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
  }
};

RunDatabaseError::RunDatabaseError(const std::string& what)
    : std::runtime_error(common::one_line(what)) {}

RunDatabase::RunDatabase(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunDatabase::RunDatabase(RunDatabase&&) noexcept = default;
RunDatabase& RunDatabase::operator=(RunDatabase&&) noexcept = default;
RunDatabase::~RunDatabase() = default;

bool RunDatabase::in_use(const std::string& dir) {
  const int fd = ::open((fs::path(dir) / "run.lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

bool RunDatabase::exists(const std::string& dir) {
  std::error_code error;
  return fs::exists(database_path(dir), error);
}

RunDatabase RunDatabase::create(const std::string& dir, const Meta& meta, RunDatabaseSync sync) {
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  impl->path = database_path(dir);
  impl->lock_fd = take_lock(dir);
  if (exists(dir)) throw RunDatabaseError("run database '" + impl->path + "' already exists");
  // A WAL or journal left without its database belongs to no database of ours: SQLite would
  // replay it into the new one.
  for (const char* suffix : {"-wal", "-shm", "-journal"}) {
    std::error_code ignored;
    fs::remove(impl->path + suffix, ignored);
  }
  try {
    impl->open(SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    impl->configure_writer(sync);
    impl->exec("BEGIN IMMEDIATE", "cannot create the schema");
    impl->exec(kSchema, "cannot create the schema");
    impl->exec(kDerivedFilesTable, "cannot create the schema");
    impl->exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(),
               "cannot create the schema");
    impl->exec(("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str(),
               "cannot create the schema");
    sqlite3_stmt* s = impl->statement("INSERT INTO meta (key, value) VALUES (?, ?)");
    for (const auto& [key, value] : meta) {
      sqlite3_reset(s);
      impl->bind_text(s, 1, key);
      impl->bind_text(s, 2, value);
      impl->step_done(s, "meta '" + key + "' (given twice?)");
    }
    impl->exec("COMMIT", "cannot create the schema");
  } catch (...) {
    // No half-made database: a later create must not find one, nor a resume a foreign one.
    const std::string path = impl->path;
    impl->statements.clear();
    sqlite3_close_v2(impl->db);
    impl->db = nullptr;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::error_code ignored;
      fs::remove(path + suffix, ignored);
    }
    throw;
  }
  return RunDatabase(std::move(impl));
}

RunDatabase RunDatabase::open_for_writing(const std::string& dir, RunDatabaseSync sync) {
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  impl->path = database_path(dir);
  impl->lock_fd = take_lock(dir);
  if (!exists(dir)) {
    throw RunDatabaseError("run directory '" + dir + "' holds no run database (run.sqlite)");
  }
  impl->open(SQLITE_OPEN_READWRITE);
  impl->check();
  if (impl->version != kSchemaVersion) {
    throw RunDatabaseError("run database '" + impl->path + "' has schema version " +
                           std::to_string(impl->version) +
                           " (poses once a second, made before trajectories); this build "
                           "reads it but continues only version " +
                           std::to_string(kSchemaVersion));
  }
  impl->quick_check();
  impl->configure_writer(sync);
  return RunDatabase(std::move(impl));
}

RunDatabase RunDatabase::open_for_reading(const std::string& dir) {
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  impl->path = database_path(dir);
  impl->read_only = true;
  if (!exists(dir)) {
    throw RunDatabaseError("run directory '" + dir + "' holds no run database (run.sqlite)");
  }
  impl->open(SQLITE_OPEN_READONLY);
  impl->check();
  return RunDatabase(std::move(impl));
}

const std::string& RunDatabase::path() const { return impl_->path; }

int RunDatabase::schema_version() const { return impl_->version; }

void RunDatabase::check_integrity() const { impl_->quick_check(); }

std::optional<std::string> RunDatabase::find_meta(const std::string& key) const {
  sqlite3_stmt* s = impl_->statement("SELECT value FROM meta WHERE key = ?");
  impl_->bind_text(s, 1, key);
  std::optional<std::string> value;
  impl_->for_each_row(s, "meta", [&](sqlite3_stmt* r) { value = impl_->column_text(r, 0); });
  return value;
}

std::string RunDatabase::meta(const std::string& key) const {
  std::optional<std::string> value = find_meta(key);
  if (!value)
    throw RunDatabaseError("run database '" + impl_->path + "' has no meta '" + key + "'");
  return *value;
}

RunDatabase::Meta RunDatabase::all_meta() const {
  Meta pairs;
  impl_->for_each_row(impl_->statement("SELECT key, value FROM meta ORDER BY key"), "meta",
                      [&](sqlite3_stmt* r) {
                        pairs.emplace_back(impl_->column_text(r, 0), impl_->column_text(r, 1));
                      });
  return pairs;
}

void RunDatabase::set_meta(const std::string& key, const std::string& value) {
  impl_->require_writable("set meta");
  sqlite3_stmt* s = impl_->statement(
      "INSERT INTO meta (key, value) VALUES (?, ?) "
      "ON CONFLICT (key) DO UPDATE SET value = excluded.value");
  impl_->bind_text(s, 1, key);
  impl_->bind_text(s, 2, value);
  impl_->step_done(s, "cannot set meta '" + key + "'");
}

void RunDatabase::erase_meta(const std::string& key) {
  impl_->require_writable("erase meta");
  sqlite3_stmt* s = impl_->statement("DELETE FROM meta WHERE key = ?");
  impl_->bind_text(s, 1, key);
  impl_->step_done(s, "cannot erase meta '" + key + "'");
}

void RunDatabase::commit(const std::vector<TransitionRow>& rows,
                         const std::vector<RewardSnapshot>& snapshots,
                         const std::vector<PoseRow>& poses, const std::string& checkpoint) {
  impl_->require_writable("commit");
  impl_->committing = true;
  impl_->commit_rows = rows.size();
  try {
    impl_->step_done(impl_->statement("BEGIN IMMEDIATE"), "cannot begin a transaction");
    impl_->insert_rows(rows);
    impl_->insert_snapshots(snapshots);
    impl_->insert_poses(poses);
    impl_->store_checkpoint(checkpoint);
    impl_->store_progress();
    impl_->step_done(impl_->statement("COMMIT"), "cannot commit");
  } catch (...) {
    impl_->committing = false;
    impl_->rollback();
    throw;
  }
  impl_->committing = false;
}

std::vector<DerivedFileDigest> RunDatabase::derived_files() const {
  std::vector<DerivedFileDigest> digests;
  if (!impl_->has_table("derived_files")) return digests;  // made before digests
  impl_->for_each_row(
      impl_->statement("SELECT name, sha256 FROM derived_files ORDER BY name"), "derived_files",
      [&](sqlite3_stmt* r) {
        digests.push_back({.name = impl_->column_text(r, 0), .sha256 = impl_->column_text(r, 1)});
      });
  return digests;
}

void RunDatabase::set_derived_files(const std::vector<DerivedFileDigest>& digests) {
  impl_->require_writable("record the derived files' digests");
  try {
    impl_->step_done(impl_->statement("BEGIN IMMEDIATE"), "cannot begin a transaction");
    // A run made before digests gets the table when it is continued.
    impl_->exec(kDerivedFilesTable, "cannot add the table derived_files");
    impl_->step_done(impl_->statement("DELETE FROM derived_files"), "derived files");
    sqlite3_stmt* s = impl_->statement("INSERT INTO derived_files (name, sha256) VALUES (?, ?)");
    for (const DerivedFileDigest& digest : digests) {
      sqlite3_reset(s);
      impl_->bind_text(s, 1, digest.name);
      impl_->bind_text(s, 2, digest.sha256);
      impl_->step_done(s, "digest of '" + digest.name + "' (given twice?)");
    }
    impl_->step_done(impl_->statement("COMMIT"), "cannot commit");
  } catch (...) {
    impl_->rollback();
    throw;
  }
}

void RunDatabase::copy_to(const std::string& dir) const {
  const std::string target = database_path(dir);
  if (exists(dir)) throw RunDatabaseError("run database '" + target + "' already exists");
  sqlite3* copy = nullptr;
  int rc =
      sqlite3_open_v2(target.c_str(), &copy, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc == SQLITE_OK) {
    sqlite3_backup* backup = sqlite3_backup_init(copy, "main", impl_->db, "main");
    if (backup == nullptr) {
      rc = sqlite3_errcode(copy);
    } else {
      sqlite3_backup_step(backup, -1);
      rc = sqlite3_backup_finish(backup);
    }
  }
  const std::string message = copy != nullptr ? sqlite3_errmsg(copy) : sqlite3_errstr(rc);
  sqlite3_close_v2(copy);
  if (rc != SQLITE_OK) {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::error_code ignored;
      fs::remove(target + suffix, ignored);
    }
    throw RunDatabaseError("cannot copy run database '" + impl_->path + "' to '" + target +
                           "': " + message);
  }
}

std::vector<TransitionRow> RunDatabase::transitions() const {
  return impl_->read_transitions(impl_->statement(
      "SELECT agent, n, state, action, goal, outcome, ending, start_robot_s, duration_s, reward, "
      "start_deg, final_deg, events FROM transitions ORDER BY rowid"));
}

std::vector<TransitionRow> RunDatabase::transitions(const std::string& agent) const {
  sqlite3_stmt* s = impl_->statement(
      "SELECT agent, n, state, action, goal, outcome, ending, start_robot_s, duration_s, reward, "
      "start_deg, final_deg, events FROM transitions WHERE agent = ? ORDER BY n");
  impl_->bind_text(s, 1, agent);
  return impl_->read_transitions(s);
}

std::map<std::string, int> RunDatabase::transition_counts() const {
  std::map<std::string, int> counts;
  impl_->for_each_row(
      impl_->statement("SELECT agent, count(*) FROM transitions GROUP BY agent"), "transitions",
      [&](sqlite3_stmt* r) { counts[impl_->column_text(r, 0)] = sqlite3_column_int(r, 1); });
  return counts;
}

std::vector<RewardSnapshot> RunDatabase::reward_snapshots(const std::string& agent) const {
  sqlite3_stmt* s =
      impl_->statement("SELECT agent, n, rewards FROM rewards WHERE agent = ? ORDER BY n");
  impl_->bind_text(s, 1, agent);
  std::vector<RewardSnapshot> snapshots;
  impl_->for_each_row(s, "rewards", [&](sqlite3_stmt* r) {
    snapshots.push_back({.agent = impl_->column_text(r, 0),
                         .n = sqlite3_column_int(r, 1),
                         .rewards = impl_->column_doubles(r, 2, "rewards")});
  });
  return snapshots;
}

std::vector<PoseRow> RunDatabase::trajectory() const {
  std::vector<PoseRow> poses;
  impl_->for_each_row(
      impl_->statement(impl_->version == 1
                           ? "SELECT robot_s, q_deg FROM poses ORDER BY robot_s, rowid"
                           : "SELECT robot_s, q_deg FROM trajectory "
                             "ORDER BY robot_s, rowid"),
      "trajectory", [&](sqlite3_stmt* r) {
        poses.push_back({.robot_s = sqlite3_column_double(r, 0),
                         .q_deg = impl_->column_doubles(r, 1, "q_deg")});
      });
  return poses;
}

std::optional<std::string> RunDatabase::checkpoint() const {
  std::optional<std::string> data;
  impl_->for_each_row(impl_->statement("SELECT data FROM checkpoints WHERE id = 1"), "checkpoints",
                      [&](sqlite3_stmt* r) { data = impl_->column_bytes(r, 0); });
  return data;
}

std::optional<double> RunDatabase::last_commit_unix_s() const {
  std::optional<double> when;
  impl_->for_each_row(impl_->statement("SELECT last_commit_unix_s FROM progress WHERE id = 1"),
                      "progress", [&](sqlite3_stmt* r) { when = sqlite3_column_double(r, 0); });
  return when;
}

}  // namespace curious::experiments
