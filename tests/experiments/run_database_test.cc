// The run database (run.sqlite): every table round-trips, only the latest checkpoint is
// kept, readers never disturb the writer, a second writer is refused and a killed one's
// lock released, and a corrupt, foreign, newer or full database fails in one line naming
// the file, losing nothing committed.
#include "run_store/run_database.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "run_store/derived_files.h"

namespace curious::experiments {
namespace {
namespace fs = std::filesystem;

TransitionRow row_of(const std::string& agent, int n) {
  return {.agent = agent,
          .n = n,
          .state = n % 81,
          .action = (n * 7) % 16,
          .goal = (n * 5) % 81,
          .outcome = (n * 3) % 81,
          .ending = n % 3 == 0 ? "timeout" : "settled",
          .start_robot_s = 1.25 * n,
          .duration_s = 0.1 + n / 3.0,
          .reward = -0.5 / n,
          .start_deg = {10.0 + n, -20.5, 1.0 / 3.0},
          .final_deg = {11.0 + n, -21.5, 2.0 / 3.0},
          .events = {{"touch", n % 2 == 0}, {"alpha", true}}};
}

std::string one_line_error(const std::function<void()>& action) {
  try {
    action();
  } catch (const RunDatabaseError& e) {
    return e.what();
  }
  return "(no RunDatabaseError)";
}

// A Google Test assertion that `message` is one line containing `part`.
void expect_one_line_with(const std::string& message, const std::string& part) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find(part), std::string::npos) << "'" << message << "' lacks '" << part << "'";
}

// Another SQLite connection to a file, as another program (Python, the sqlite3 shell) has.
class RawSqlite {
 public:
  explicit RawSqlite(const std::string& path,
                     int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) {
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << "cannot open " << path << ": " << sqlite3_errmsg(db_);
    }
  }
  RawSqlite(const RawSqlite&) = delete;
  RawSqlite& operator=(const RawSqlite&) = delete;
  ~RawSqlite() { sqlite3_close_v2(db_); }

  void exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << (error != nullptr ? error : "?");
    }
    sqlite3_free(error);
  }
  long long integer(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    long long value = -1;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      value = sqlite3_column_int64(s, 0);
    } else {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_finalize(s);
    return value;
  }

 private:
  sqlite3* db_ = nullptr;
};

class RunDatabaseTest : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = (fs::path(testing::TempDir()) /
            ("run_database_" + std::string(info->name()) + "_" + std::to_string(getpid())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (fs::path(dir_) / "run.sqlite").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunDatabase create() {
    return RunDatabase::create(dir_, {{"experiment", "test"}, {"seed", "7"}});
  }

  // A run of `count` transitions of agent "a", one commit each, closed again.
  void make_run(int count, const std::string& checkpoint = "cp") {
    RunDatabase db = create();
    for (int n = 1; n <= count; ++n)
      db.commit({row_of("a", n)}, {}, {}, checkpoint + std::to_string(n));
  }

  void write_file(const std::string& bytes) { std::ofstream(path_, std::ios::binary) << bytes; }

  std::string dir_, path_;
};

TEST_F(RunDatabaseTest, EveryTableRoundTrips) {
  const double before = static_cast<double>(std::time(nullptr)) - 1;
  {
    RunDatabase db = RunDatabase::create(
        dir_, {{"experiment", "table"}, {"seed", "42"}, {"spec", "line one\nline two"}});
    EXPECT_EQ(db.path(), path_);
    EXPECT_FALSE(db.checkpoint().has_value());
    EXPECT_FALSE(db.last_commit_unix_s().has_value());
    // Committed out of order: transitions() keeps the commit order, transitions(agent) n's.
    db.commit({row_of("torso", 2), row_of("left", 1), row_of("torso", 1)},
              {{.agent = "torso", .n = 0, .rewards = {1.0, 2.0, 3.0}}},
              {{.robot_s = 1.0, .q_deg = {1, 2, 3, 4}}, {.robot_s = 0.0, .q_deg = {0, 0, 0, 0}}},
              "first");
    TransitionRow empty = {.agent = "left", .n = 2, .ending = "timeout"};  // empty vectors
    db.commit(
        {empty},
        {{.agent = "torso", .n = 3, .rewards = {}}, {.agent = "left", .n = 2, .rewards = {-1}}},
        {{.robot_s = 0.5, .q_deg = {5, 6, 7, 8}}}, "second");
    db.set_meta("seed", "43");
    db.set_meta("finished", "yes");
  }
  const double after = static_cast<double>(std::time(nullptr)) + 1;

  RunDatabase db = RunDatabase::open_for_reading(dir_);
  EXPECT_EQ(db.meta("experiment"), "table");
  EXPECT_EQ(db.meta("seed"), "43");
  EXPECT_EQ(db.meta("spec"), "line one\nline two");
  EXPECT_EQ(db.find_meta("finished"), "yes");
  EXPECT_EQ(db.find_meta("absent"), std::nullopt);
  {
    RunDatabase writer = RunDatabase::open_for_writing(dir_);
    writer.set_meta("gone", "soon");
    writer.erase_meta("gone");
    writer.erase_meta("never there");
  }
  EXPECT_EQ(db.find_meta("gone"), std::nullopt);
  expect_one_line_with(one_line_error([&] { db.meta("absent"); }),
                       "run database '" + path_ + "' has no meta 'absent'");
  EXPECT_EQ(db.all_meta(), (RunDatabase::Meta{{"experiment", "table"},
                                              {"finished", "yes"},
                                              {"seed", "43"},
                                              {"spec", "line one\nline two"}}));

  TransitionRow empty = {.agent = "left", .n = 2, .ending = "timeout"};
  EXPECT_EQ(db.transitions(), (std::vector<TransitionRow>{row_of("torso", 2), row_of("left", 1),
                                                          row_of("torso", 1), empty}));
  EXPECT_EQ(db.transitions("torso"),
            (std::vector<TransitionRow>{row_of("torso", 1), row_of("torso", 2)}));
  EXPECT_EQ(db.transitions("left"), (std::vector<TransitionRow>{row_of("left", 1), empty}));
  EXPECT_TRUE(db.transitions("nobody").empty());
  EXPECT_EQ(db.transition_counts(), (std::map<std::string, int>{{"left", 2}, {"torso", 2}}));
  // Events keep their order, not an alphabetical one.
  EXPECT_EQ(db.transitions("torso")[0].events.front().first, "touch");

  EXPECT_EQ(db.reward_snapshots("torso"),
            (std::vector<RewardSnapshot>{{.agent = "torso", .n = 0, .rewards = {1.0, 2.0, 3.0}},
                                         {.agent = "torso", .n = 3, .rewards = {}}}));
  EXPECT_EQ(db.reward_snapshots("left"),
            (std::vector<RewardSnapshot>{{.agent = "left", .n = 2, .rewards = {-1}}}));
  EXPECT_EQ(db.trajectory(), (std::vector<PoseRow>{{.robot_s = 0.0, .q_deg = {0, 0, 0, 0}},
                                                   {.robot_s = 0.5, .q_deg = {5, 6, 7, 8}},
                                                   {.robot_s = 1.0, .q_deg = {1, 2, 3, 4}}}));
  EXPECT_EQ(db.checkpoint(), "second");
  ASSERT_TRUE(db.last_commit_unix_s().has_value());
  EXPECT_GE(*db.last_commit_unix_s(), before);
  EXPECT_LE(*db.last_commit_unix_s(), after);
}

TEST_F(RunDatabaseTest, DoublesRoundTripBitForBit) {
  const std::vector<double> odd = {std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(),
                                   -0.0,
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::max(),
                                   0.1 + 0.2};
  {
    RunDatabase db = create();
    TransitionRow row = row_of("a", 1);
    row.start_deg = odd;
    row.reward = 0.1 + 0.2;
    db.commit({row}, {{.agent = "a", .n = 1, .rewards = odd}}, {{.robot_s = 0.1, .q_deg = odd}},
              "x");
  }
  RunDatabase db = RunDatabase::open_for_reading(dir_);
  auto bits = [](const std::vector<double>& values) {
    std::vector<std::uint64_t> out;
    for (double v : values) out.push_back(std::bit_cast<std::uint64_t>(v));
    return out;
  };
  EXPECT_EQ(bits(db.transitions()[0].start_deg), bits(odd));
  EXPECT_EQ(db.transitions()[0].reward, 0.1 + 0.2);
  EXPECT_EQ(bits(db.reward_snapshots("a")[0].rewards), bits(odd));
  EXPECT_EQ(bits(db.trajectory()[0].q_deg), bits(odd));
}

TEST_F(RunDatabaseTest, OnlyTheLatestCheckpointIsKept) {
  RunDatabase db = create();
  for (int n = 1; n <= 5; ++n) {
    db.commit({row_of("a", n)}, {}, {}, "checkpoint " + std::to_string(n));
    EXPECT_EQ(RawSqlite(path_).integer("SELECT count(*) FROM checkpoints"), 1);
  }
  EXPECT_EQ(db.checkpoint(), "checkpoint 5");
  EXPECT_EQ(RunDatabase::open_for_reading(dir_).checkpoint(), "checkpoint 5");
  // A commit without one (a robot that has no checkpoints) leaves none, not a stale one.
  db.commit({row_of("a", 6)}, {}, {}, "");
  EXPECT_EQ(db.checkpoint(), std::nullopt);
  EXPECT_EQ(RawSqlite(path_).integer("SELECT count(*) FROM checkpoints"), 0);
}

TEST_F(RunDatabaseTest, CheckpointsWithZeroBytesRoundTrip) {
  std::string every_byte;
  for (int i = 0; i < 256; ++i) every_byte.push_back(static_cast<char>(i));
  std::string zeros(4096, '\0');
  std::string random(100000, '\0');
  std::mt19937 generator(3);
  for (char& c : random) c = static_cast<char>(generator() & 0xff);
  RunDatabase db = create();
  int n = 0;
  for (const std::string& checkpoint :
       {std::string("a\0b\0\0c", 6), every_byte, zeros, random, std::string(1, '\0')}) {
    db.commit({row_of("a", ++n)}, {}, {}, checkpoint);
    EXPECT_EQ(db.checkpoint(), checkpoint);
    EXPECT_EQ(RunDatabase::open_for_reading(dir_).checkpoint(), checkpoint);
  }
}

TEST_F(RunDatabaseTest, AReaderSeesCommitsAndNeverBlocksTheWriter) {
  RunDatabase writer = create();
  writer.commit({row_of("a", 1)}, {}, {}, "1");
  RunDatabase reader = RunDatabase::open_for_reading(dir_);
  EXPECT_EQ(reader.transition_counts(), (std::map<std::string, int>{{"a", 1}}));
  // Another program in the middle of a read transaction (Python iterating a cursor).
  RawSqlite python(path_, SQLITE_OPEN_READONLY);
  python.exec("BEGIN");
  EXPECT_EQ(python.integer("SELECT count(*) FROM transitions"), 1);
  writer.commit({row_of("a", 2)}, {}, {{.robot_s = 1, .q_deg = {1}}}, "2");
  writer.commit({row_of("a", 3)}, {}, {}, "3");
  EXPECT_EQ(python.integer("SELECT count(*) FROM transitions"), 1);  // its snapshot
  python.exec("COMMIT");
  EXPECT_EQ(python.integer("SELECT count(*) FROM transitions"), 3);
  EXPECT_EQ(reader.transitions("a").size(), 3u);
  EXPECT_EQ(reader.checkpoint(), "3");
  EXPECT_EQ(reader.trajectory().size(), 1u);
  // A reader cannot write, and says so.
  expect_one_line_with(one_line_error([&] { reader.commit({row_of("a", 4)}, {}, {}, "4"); }),
                       "run database '" + path_ + "' is open for reading only");
  expect_one_line_with(one_line_error([&] { reader.set_meta("k", "v"); }), "reading only");
}

TEST_F(RunDatabaseTest, AReaderOpensAClosedRun) {
  make_run(3);
  EXPECT_TRUE(RunDatabase::exists(dir_));
  EXPECT_EQ(RunDatabase::open_for_reading(dir_).transitions().size(), 3u);
  EXPECT_EQ(RunDatabase::open_for_reading(dir_).meta("experiment"), "test");
}

TEST_F(RunDatabaseTest, ASecondWriterInTheSameProcessIsRefused) {
  const std::string in_use = "run directory '" + dir_ + "' is in use by another process (pid " +
                             std::to_string(getpid()) + ")";
  {
    RunDatabase first = create();
    expect_one_line_with(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), in_use);
    expect_one_line_with(one_line_error([&] { create(); }), in_use);
    // The lock moves with the object.
    RunDatabase moved = std::move(first);
    expect_one_line_with(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), in_use);
    moved.commit({row_of("a", 1)}, {}, {}, "1");
    // A plain flock on the lock file, as the flock(1) tool takes it, conflicts too.
    const int fd = ::open((fs::path(dir_) / "run.lock").c_str(), O_RDWR);
    ASSERT_GE(fd, 0);
    EXPECT_NE(flock(fd, LOCK_EX | LOCK_NB), 0);
    ::close(fd);
  }
  RunDatabase again = RunDatabase::open_for_writing(dir_);
  EXPECT_EQ(again.transition_counts().at("a"), 1);
}

// Runs `child` in a forked process; what it writes to the pipe comes back.
struct Child {
  pid_t pid = -1;
  int from_child = -1;
};

Child fork_child(const std::function<void(int to_parent)>& child) {
  int fds[2];
  if (pipe(fds) != 0) ADD_FAILURE() << "pipe";
  const pid_t pid = fork();
  if (pid == 0) {
    ::close(fds[0]);
    try {
      child(fds[1]);
    } catch (const std::exception& e) {
      const std::string message = std::string("child: ") + e.what() + "\n";
      if (write(fds[1], message.data(), message.size()) < 0) _exit(3);
      _exit(2);
    }
    _exit(0);
  }
  ::close(fds[1]);
  return {.pid = pid, .from_child = fds[0]};
}

void send(int fd, const std::string& text) {
  if (write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) _exit(4);
}

// Reads one line (up to '\n') or everything until the child closes the pipe.
std::string read_line(int fd) {
  std::string line;
  char c = 0;
  while (read(fd, &c, 1) == 1 && c != '\n') line.push_back(c);
  return line;
}

// The child's exit: its code, or 128 + the signal that killed it.
int wait_for(const Child& child) {
  int status = 0;
  waitpid(child.pid, &status, 0);
  ::close(child.from_child);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST_F(RunDatabaseTest, ASecondWriterInAnotherProcessIsRefused) {
  RunDatabase writer = create();
  writer.commit({row_of("a", 1)}, {}, {}, "1");
  const Child child = fork_child([&](int to_parent) {
    send(to_parent, one_line_error([&] { RunDatabase::open_for_writing(dir_); }) + "\n");
  });
  const std::string message = read_line(child.from_child);
  EXPECT_EQ(wait_for(child), 0);
  expect_one_line_with(message, "run directory '" + dir_ + "' is in use by another process (pid " +
                                    std::to_string(getpid()) + ")");
  // The refused writer changed nothing.
  writer.commit({row_of("a", 2)}, {}, {}, "2");
  EXPECT_EQ(writer.transition_counts().at("a"), 2);
}

TEST_F(RunDatabaseTest, TheLockOfAKilledWriterIsReleased) {
  make_run(2);
  for (const bool kills_itself : {true, false}) {
    const Child child = fork_child([&](int to_parent) {
      RunDatabase db = RunDatabase::open_for_writing(dir_);
      const int n = db.transition_counts().at("a") + 1;
      db.commit({row_of("a", n)}, {}, {}, "killed " + std::to_string(n));
      send(to_parent, "committed\n");
      if (kills_itself) raise(SIGKILL);
      pause();  // until the parent kills it, the lock held
    });
    EXPECT_EQ(read_line(child.from_child), "committed");
    if (!kills_itself) {
      expect_one_line_with(one_line_error([&] { RunDatabase::open_for_writing(dir_); }),
                           "run directory '" + dir_ + "' is in use by another process (pid " +
                               std::to_string(child.pid) + ")");
      kill(child.pid, SIGKILL);
    }
    EXPECT_EQ(wait_for(child), 128 + SIGKILL);
  }
  // Nothing the killed writers committed is lost, and the next writer goes on.
  RunDatabase db = RunDatabase::open_for_writing(dir_);
  EXPECT_EQ(db.transitions("a").size(), 4u);
  EXPECT_EQ(db.checkpoint(), "killed 4");
  db.commit({row_of("a", 5)}, {}, {}, "5");
}

TEST_F(RunDatabaseTest, RandomBytesAreNotASQLiteDatabase) {
  std::string bytes(8192, '\0');
  std::mt19937 generator(11);
  for (char& c : bytes) c = static_cast<char>(generator() & 0xff);
  write_file(bytes);
  const std::string expected =
      "run database '" + path_ + "' is not a SQLite database (file is not a database)";
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_reading(dir_); }), expected);
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), expected);
  // Refused to create over it, and left as it was.
  expect_one_line_with(one_line_error([&] { create(); }),
                       "run database '" + path_ + "' already exists");
  EXPECT_EQ(fs::file_size(path_), bytes.size());
}

TEST_F(RunDatabaseTest, ADamagedDatabaseIsRefusedByTheWriter) {
  make_run(200);
  ASSERT_FALSE(fs::exists(path_ + "-wal"));  // closed: everything is in run.sqlite
  const auto size = fs::file_size(path_);
  ASSERT_GT(size, 4 * 4096u);
  {
    std::fstream file(path_, std::ios::binary | std::ios::in | std::ios::out);
    file.seekp(2 * 4096);  // pages 3 and 4: b-tree pages, the header left intact
    std::mt19937 generator(5);
    for (int i = 0; i < 2 * 4096; ++i) file.put(static_cast<char>(generator() & 0xff));
  }
  const std::string message = one_line_error([&] { RunDatabase::open_for_writing(dir_); });
  expect_one_line_with(message, "run database '" + path_ + "' is ");
  EXPECT_TRUE(message.find("corrupt") != std::string::npos ||
              message.find("not a SQLite database") != std::string::npos)
      << message;
}

TEST_F(RunDatabaseTest, AForeignSQLiteFileIsNotARunDatabase) {
  RawSqlite(path_).exec("CREATE TABLE addresses (name TEXT, street TEXT)");
  const std::string expected = "run database '" + path_ + "' is not a curious run database";
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_reading(dir_); }), expected);
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), expected);
  // An empty file is an empty SQLite database to SQLite: not ours either.
  fs::remove(path_);
  write_file("");
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_reading(dir_); }), expected);
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), expected);
}

TEST_F(RunDatabaseTest, ARunDatabaseWithoutATableIsNotOne) {
  make_run(1);
  RawSqlite(path_).exec("DROP TABLE trajectory");
  const std::string expected =
      "run database '" + path_ + "' is not a curious run database (no table trajectory)";
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_reading(dir_); }), expected);
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), expected);
}

int open_file_descriptors() {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator("/proc/self/fd")) ++count;
  return count;
}

TEST_F(RunDatabaseTest, NothingIsLeftOpen) {
  make_run(1);  // SQLite's first use opens what it keeps for the process
  const int before = open_file_descriptors();
  for (int i = 0; i < 3; ++i) {
    {
      RunDatabase writer = RunDatabase::open_for_writing(dir_);
      writer.commit({row_of("b", i + 1)}, {}, {}, "b");
      RunDatabase reader = RunDatabase::open_for_reading(dir_);
      EXPECT_FALSE(reader.transitions().empty());
      one_line_error([&] { RunDatabase::open_for_writing(dir_); });  // refused: in use
    }
    RawSqlite(path_).exec("PRAGMA user_version = 9");
    one_line_error([&] { RunDatabase::open_for_writing(dir_); });  // refused: newer
    one_line_error([&] { RunDatabase::open_for_reading(dir_); });
    RawSqlite(path_).exec("PRAGMA user_version = 2");
  }
  EXPECT_EQ(open_file_descriptors(), before);
}

TEST_F(RunDatabaseTest, ANewerSchemaIsRefused) {
  make_run(1);
  RawSqlite(path_).exec("PRAGMA user_version = 3");
  const std::string expected =
      "run database '" + path_ + "' has schema version 3; this build reads version 2";
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_reading(dir_); }), expected);
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), expected);
}

// A run made before trajectories (schema 1, its poses once a second) is still read, its
// poses as the trajectory, but not continued.
TEST_F(RunDatabaseTest, AVersionOneRunIsReadButNotContinued) {
  {
    RunDatabase db = create();
    db.commit({row_of("a", 1)}, {},
              {{.robot_s = 0.0, .q_deg = {1, 2}}, {.robot_s = 1.0, .q_deg = {3, 4}}}, "c");
  }
  {
    RawSqlite raw(path_);
    raw.exec("ALTER TABLE trajectory RENAME TO poses");
    raw.exec("PRAGMA user_version = 1");
  }
  RunDatabase reader = RunDatabase::open_for_reading(dir_);
  EXPECT_EQ(reader.schema_version(), 1);
  EXPECT_EQ(reader.trajectory(), (std::vector<PoseRow>{{.robot_s = 0.0, .q_deg = {1, 2}},
                                                       {.robot_s = 1.0, .q_deg = {3, 4}}}));
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_writing(dir_); }),
            "run database '" + path_ +
                "' has schema version 1 (poses once a second, made before trajectories); this "
                "build reads it but continues only version 2");
}

TEST_F(RunDatabaseTest, MissingDatabasesAndDirectoriesAreNamed) {
  EXPECT_FALSE(RunDatabase::exists(dir_));
  const std::string none = "run directory '" + dir_ + "' holds no run database (run.sqlite)";
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_reading(dir_); }), none);
  EXPECT_EQ(one_line_error([&] { RunDatabase::open_for_writing(dir_); }), none);
  const std::string gone = dir_ + "/nowhere";
  expect_one_line_with(one_line_error([&] { RunDatabase::create(gone, {}); }), gone);
}

TEST_F(RunDatabaseTest, AFailedCreateLeavesNoDatabase) {
  const std::string message = one_line_error([&] {
    RunDatabase::create(dir_, {{"seed", "1"}, {"seed", "2"}});
  });
  expect_one_line_with(message, "run database '" + path_ + "': meta 'seed'");
  EXPECT_FALSE(RunDatabase::exists(dir_));
  create();  // and the lock was released
}

TEST_F(RunDatabaseTest, ACreateOverARunIsRefused) {
  make_run(1);
  expect_one_line_with(one_line_error([&] { create(); }),
                       "run database '" + path_ + "' already exists");
  EXPECT_EQ(RunDatabase::open_for_reading(dir_).transitions().size(), 1u);
}

TEST_F(RunDatabaseTest, ADuplicateTransitionIsRefusedAndNothingOfItsCommitStored) {
  RunDatabase db = create();
  db.commit({row_of("a", 1)}, {}, {}, "1");
  const std::string duplicate =
      "run database '" + path_ + "': transition a #1 is already stored (duplicate agent and n)";
  // A stored one, and twice in one commit; neither leaves anything of its commit.
  expect_one_line_with(one_line_error([&] {
                         db.commit({row_of("a", 2), row_of("a", 1)}, {}, {{}}, "bad");
                       }),
                       duplicate);
  expect_one_line_with(one_line_error([&] {
                         db.commit({row_of("b", 1), row_of("b", 1)}, {}, {}, "bad");
                       }),
                       "transition b #1 is already stored");
  expect_one_line_with(
      one_line_error([&] {
        db.commit({row_of("a", 2)},
                  {{.agent = "a", .n = 1, .rewards = {}}, {.agent = "a", .n = 1, .rewards = {}}},
                  {}, "bad");
      }),
      "reward snapshot a #1 is already stored");
  TransitionRow twice = row_of("a", 2);
  twice.events = {{"touch", true}, {"touch", false}};
  expect_one_line_with(one_line_error([&] { db.commit({twice}, {}, {}, "bad"); }),
                       "transition a #2: event 'touch' twice");
  EXPECT_EQ(db.transitions(), std::vector<TransitionRow>{row_of("a", 1)});
  EXPECT_TRUE(db.trajectory().empty());
  EXPECT_EQ(db.checkpoint(), "1");
  // The same object goes on.
  db.commit({row_of("a", 2)}, {}, {}, "2");
  EXPECT_EQ(db.transitions("a").size(), 2u);
}

// The child's part of the disk-full tests: commits under a file-size limit too small for
// a big checkpoint, says what the failed commit said, then (if `recovers`) raises the
// limit again and commits the same with the same object.
void commit_under_a_file_size_limit(const std::string& dir, bool recovers, int to_parent) {
  RunDatabase db = RunDatabase::open_for_writing(dir);
  db.commit({row_of("a", 6)}, {}, {}, "small 6");
  signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of killing the process
  rlimit saved{};
  getrlimit(RLIMIT_FSIZE, &saved);
  rlimit limit = saved;
  limit.rlim_cur = 512 * 1024;
  setrlimit(RLIMIT_FSIZE, &limit);
  const std::string big(2 * 1024 * 1024, 'x');
  const std::vector<TransitionRow> rows = {row_of("a", 7), row_of("b", 1)};
  const std::vector<PoseRow> poses = {{.robot_s = 7, .q_deg = {7}}};
  send(to_parent, one_line_error([&] { db.commit(rows, {}, poses, big); }) + "\n");
  if (!recovers) _exit(0);  // dies at once, closing nothing
  setrlimit(RLIMIT_FSIZE, &saved);
  db.commit(rows, {}, poses, big);
  db.commit({row_of("a", 8)}, {}, {}, "small 8");
}

TEST_F(RunDatabaseTest, AFullDiskLosesNothingCommitted) {
  for (const bool recovers : {false, true}) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    make_run(5);
    const Child child = fork_child(
        [&](int to_parent) { commit_under_a_file_size_limit(dir_, recovers, to_parent); });
    const std::string message = read_line(child.from_child);
    EXPECT_EQ(wait_for(child), 0) << read_line(child.from_child);
    expect_one_line_with(
        message, "run database '" + path_ + "': disk full while committing 2 transition(s): ");
    expect_one_line_with(message, "nothing of this commit was stored");
    expect_one_line_with(message, "(File too large)");

    RunDatabase db = RunDatabase::open_for_reading(dir_);
    std::vector<TransitionRow> expected;
    for (int n = 1; n <= 6; ++n) expected.push_back(row_of("a", n));
    if (recovers) {
      expected.push_back(row_of("a", 7));
      expected.push_back(row_of("b", 1));
      expected.push_back(row_of("a", 8));
    }
    EXPECT_EQ(db.transitions(), expected) << "recovers " << recovers;
    EXPECT_EQ(db.checkpoint(), recovers ? "small 8" : "small 6");
    EXPECT_EQ(db.trajectory().size(), recovers ? 1u : 0u);
    // And a writer continues it.
    RunDatabase writer = RunDatabase::open_for_writing(dir_);
    writer.commit({row_of("a", 9)}, {}, {}, "9");
  }
}

}  // namespace
}  // namespace curious::experiments

namespace curious::experiments {
namespace {

// --- an untrusted file: SQLite's defences --------------------------------------------------

// A trigger planted in a run database that our own insert would fire, and that uses a
// virtual table (code of SQLite's extensions, full-text search here, where memory-safety
// bugs have been found and exploited through crafted files): the file is refused when it is
// opened, so the trigger's work never lands. (Behind that, trusted_schema=OFF would refuse
// the statement.)
TEST_F(RunDatabaseTest, APlantedTriggerMayNotUseAVirtualTable) {
  make_run(1);
  {
    RawSqlite raw(path_);
    raw.exec("CREATE VIRTUAL TABLE notes USING fts4(body)");
    raw.exec(
        "CREATE TRIGGER planted AFTER INSERT ON meta BEGIN "
        "INSERT INTO notes (body) VALUES (new.value); END");
  }
  // No run database has a trigger: the file is refused before anything can fire it (the
  // defensive settings stay as the second line of defence).
  expect_one_line_with(one_line_error([&] { RunDatabase::open_for_writing(dir_); }),
                       "holds a trigger 'planted'");
  expect_one_line_with(one_line_error([&] { RunDatabase::open_for_reading(dir_); }),
                       "holds a trigger 'planted'");
  EXPECT_EQ(RawSqlite(path_).integer("SELECT count(*) FROM notes"), 0);
}

// In defensive mode a statement cannot write what only SQLite itself should: here a
// full-text index's shadow table, through a trigger the file brings.
TEST_F(RunDatabaseTest, APlantedTriggerMayNotWriteAShadowTable) {
  make_run(1);
  {
    RawSqlite raw(path_);
    raw.exec("CREATE VIRTUAL TABLE notes USING fts4(body)");
    raw.exec(
        "CREATE TRIGGER planted AFTER INSERT ON meta BEGIN "
        "INSERT INTO notes_content (docid, c0body) VALUES (7, new.value); END");
  }
  expect_one_line_with(one_line_error([&] { RunDatabase::open_for_writing(dir_); }),
                       "holds a trigger 'planted'");
  EXPECT_EQ(RawSqlite(path_).integer("SELECT count(*) FROM notes_content"), 0);
}

// --- the derived files' digests ------------------------------------------------------------

TEST_F(RunDatabaseTest, DerivedFileDigestsRoundTripAndAreReplaced) {
  RunDatabase db = create();
  EXPECT_TRUE(db.derived_files().empty());
  const std::vector<DerivedFileDigest> digests = {{"model.json", std::string(64, 'a')},
                                                  {"summary.json", std::string(64, 'b')}};
  db.set_derived_files(digests);
  EXPECT_EQ(db.derived_files(), digests);
  EXPECT_EQ(RunDatabase::open_for_reading(dir_).derived_files(), digests);
  db.set_derived_files({{"spec.yaml", std::string(64, 'c')}});
  EXPECT_EQ(db.derived_files(),
            (std::vector<DerivedFileDigest>{{"spec.yaml", std::string(64, 'c')}}));
  db.set_derived_files({});
  EXPECT_TRUE(db.derived_files().empty());
}

// A run made before digests has no table for them: read as having none, and given the table
// when a writer records them.
TEST_F(RunDatabaseTest, ARunMadeBeforeDigestsReadsAsHavingNone) {
  make_run(2);
  RawSqlite(path_).exec("DROP TABLE derived_files");
  EXPECT_TRUE(RunDatabase::open_for_reading(dir_).derived_files().empty());
  EXPECT_EQ(RunDatabase::open_for_reading(dir_).transitions().size(), 2u);
  RunDatabase::open_for_writing(dir_).set_derived_files({{"summary.json", std::string(64, 'd')}});
  EXPECT_EQ(RunDatabase::open_for_reading(dir_).derived_files().size(), 1u);
}

TEST_F(RunDatabaseTest, AReaderCannotRecordDigests) {
  make_run(1);
  expect_one_line_with(
      one_line_error([&] { RunDatabase::open_for_reading(dir_).set_derived_files({}); }),
      "open for reading only");
}

TEST_F(RunDatabaseTest, ACopyHoldsTheSameRun) {
  make_run(3);
  const std::string copy = dir_ + "/copy";
  fs::create_directories(copy);
  RunDatabase::open_for_reading(dir_).copy_to(copy);
  const RunDatabase copied = RunDatabase::open_for_reading(copy);
  EXPECT_EQ(copied.transitions(), RunDatabase::open_for_reading(dir_).transitions());
  EXPECT_EQ(copied.meta("seed"), "7");
  EXPECT_EQ(copied.checkpoint(), std::optional<std::string>("cp3"));
  expect_one_line_with(one_line_error([&] { RunDatabase::open_for_reading(dir_).copy_to(copy); }),
                       "already exists");
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST_F(RunDatabaseTest, ADerivedFileChangedOrMissingIsNamed) {
  write_text(fs::path(dir_) / "model.json", "{\"model\": 1}\n");
  write_text(fs::path(dir_) / "transitions.csv", "transition\n1\n");
  write_text(fs::path(dir_) / "figures.txt", "not derived\n");
  RunDatabase db = create();
  const auto digests = digest_derived_files(dir_);
  ASSERT_EQ(digests.size(), 2u);
  EXPECT_EQ(digests[0].name, "model.json");
  EXPECT_EQ(digests[1].name, "transitions.csv");
  db.set_derived_files(digests);
  EXPECT_FALSE(first_changed_derived_file(db, dir_));
  require_derived_files_unchanged(dir_);

  write_text(fs::path(dir_) / "transitions.csv", "transition\n2\n");
  auto fault = first_changed_derived_file(db, dir_);
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->path, dir_ + "/transitions.csv");
  EXPECT_EQ(fault->what, "does not match its recorded digest");
  try {
    require_derived_files_unchanged(dir_);
    ADD_FAILURE() << "a changed file was not refused";
  } catch (const std::runtime_error& e) {
    expect_one_line_with(e.what(), dir_ + "/transitions.csv does not match its recorded digest");
    expect_one_line_with(e.what(), "an export of the run writes fresh files from its database");
  }
  fs::remove(fs::path(dir_) / "model.json");
  fault = first_changed_derived_file(db, dir_);
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->path, dir_ + "/model.json");
  EXPECT_EQ(fault->what, "is missing");
}

TEST(DerivedFiles, TheFilesWrittenFromTheDatabase) {
  for (const char* name :
       {"summary.json", "spec.yaml", "model.json", "model_torso.json", "transitions.csv",
        "transitions_left_arm.csv", "rewards.csv", "growth.json"}) {
    EXPECT_TRUE(is_derived_file(name)) << name;
  }
  for (const char* name :
       {"run.sqlite", "run.lock", "poses.csv", "planners.md", "model.txt", "notes.json"}) {
    EXPECT_FALSE(is_derived_file(name)) << name;
  }
}

}  // namespace
}  // namespace curious::experiments
