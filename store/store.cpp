// SPDX-License-Identifier: Apache-2.0
#include "store/store.h"

#include <sqlite3.h>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/query/relation_spec.h"
#include "incremental/checkpoint.h"
#include "incremental/update_batch.h"

namespace semap::store {
namespace {

namespace fs = std::filesystem;

// 'SEMP': PRAGMA application_id of a semap store.
constexpr int32_t kApplicationId = 0x53454D50;

constexpr const char* kSchema = R"sql(
CREATE TABLE scene(
  id INTEGER PRIMARY KEY CHECK (id = 1),
  source TEXT NOT NULL,
  base_dir TEXT NOT NULL,
  text TEXT NOT NULL,
  created REAL NOT NULL);
CREATE TABLE batches(
  seq INTEGER PRIMARY KEY,
  t REAL NOT NULL,
  updates TEXT NOT NULL,
  changes INTEGER NOT NULL,
  changes_hash INTEGER NOT NULL);
CREATE TABLE snapshots(
  seq INTEGER PRIMARY KEY,
  t REAL NOT NULL,
  checkpoint TEXT NOT NULL,
  facts INTEGER NOT NULL,
  facts_hash INTEGER NOT NULL);
CREATE TABLE history(
  id INTEGER PRIMARY KEY,
  rel TEXT NOT NULL,
  subject TEXT NOT NULL,
  object TEXT NOT NULL,
  label TEXT NOT NULL,
  value REAL,
  from_seq INTEGER NOT NULL,
  to_seq INTEGER,
  t_from REAL,
  t_to REAL);
CREATE INDEX history_fact ON history(rel, subject, object, from_seq);
CREATE INDEX history_open ON history(rel, subject, object) WHERE to_seq IS NULL;
CREATE INDEX history_closed ON history(t_to) WHERE to_seq IS NOT NULL;
)sql";

double WallSeconds() {
  return std::chrono::duration<double>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// FNV-1a over the change lines as the change stream prints them.
int64_t HashLines(const std::vector<ChangeLine>& lines) {
  uint64_t h = 1469598103934665603ull;
  for (const ChangeLine& l : lines) {
    ChangeLine copy = l;
    copy.seq = 0;
    for (unsigned char c : FormatChangeLine(copy) + "\n") {
      h = (h ^ c) * 1099511628211ull;
    }
  }
  return static_cast<int64_t>(h);
}

// The batch's time: the latest `t` of its updates, else now.
double BatchTime(const incremental::UpdateBatch& batch) {
  std::optional<double> t;
  for (const incremental::Update& u : batch.updates) {
    if (u.t && (!t || *u.t > *t)) t = u.t;
  }
  return t ? *t : WallSeconds();
}

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using Db = std::unique_ptr<sqlite3, DbCloser>;

// One prepared statement, reset after each use.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) {
      fail_ = sqlite3_errmsg(db);
    }
  }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt() { sqlite3_finalize(s_); }

  const std::string& prepare_error() const { return fail_; }
  Stmt& Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()),
                      SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& Bind(int i, int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& Bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& Bind(int i, const std::optional<double>& v) {
    if (v) return Bind(i, *v);
    sqlite3_bind_null(s_, i);
    return *this;
  }
  /** Steps once: SQLITE_ROW, SQLITE_DONE or an error code. */
  int Step() { return sqlite3_step(s_); }
  void Reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  sqlite3_stmt* get() { return s_; }

  bool IsNull(int c) { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  int64_t Int(int c) { return sqlite3_column_int64(s_, c); }
  double Real(int c) { return sqlite3_column_double(s_, c); }
  std::string Text(int c) {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? std::string(reinterpret_cast<const char*>(t),
                           static_cast<size_t>(sqlite3_column_bytes(s_, c)))
             : std::string();
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  std::string fail_;
};

Error SqlError(const std::string& path, sqlite3* db, const std::string& what) {
  const int code = db ? sqlite3_extended_errcode(db) : SQLITE_ERROR;
  const std::string msg = db ? sqlite3_errmsg(db) : "cannot open";
  const int primary = code & 0xff;
  if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT) {
    return Error(ErrorCode::kParse, "store " + path,
                 "the file is not a semap store or is corrupt (" + what +
                     ": " + msg + ")");
  }
  return Error(ErrorCode::kInvalidState, "store " + path, what + ": " + msg);
}

void Exec(sqlite3* db, const std::string& path, const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    sqlite3_free(err);
    throw SqlError(path, db, sql.substr(0, sql.find_first_of("(\n")));
  }
}

int64_t PragmaInt(sqlite3* db, const std::string& path,
                  const std::string& pragma) {
  Stmt s(db, "PRAGMA " + pragma);
  if (!s.prepare_error().empty()) throw SqlError(path, db, "PRAGMA " + pragma);
  if (s.Step() != SQLITE_ROW) throw SqlError(path, db, "PRAGMA " + pragma);
  return s.Int(0);
}

Db OpenDb(const std::string& path, int flags) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  Db db(raw);
  if (rc != SQLITE_OK) throw SqlError(path, raw, "open");
  sqlite3_busy_timeout(raw, 10000);
  sqlite3_extended_result_codes(raw, 1);
  return db;
}

void Configure(sqlite3* db, const std::string& path,
               const StoreOptions& options) {
  Stmt wal(db, "PRAGMA journal_mode=WAL");
  if (wal.Step() != SQLITE_ROW || wal.Text(0) != "wal") {
    throw SqlError(path, db, "PRAGMA journal_mode=WAL");
  }
  Exec(db, path,
       std::string("PRAGMA synchronous=") +
           (options.sync == Sync::kFull ? "FULL" : "NORMAL"));
  if (options.max_bytes > 0) {
    const int64_t page = PragmaInt(db, path, "page_size");
    Exec(db, path,
         "PRAGMA max_page_count=" +
             std::to_string(std::max<int64_t>(
                 1, static_cast<int64_t>(options.max_bytes) / page)));
  }
}

// Refuses a file that is not a store of this schema.
void CheckFormat(sqlite3* db, const std::string& path) {
  const int64_t app = PragmaInt(db, path, "application_id");
  if (app != kApplicationId) {
    throw Error(ErrorCode::kParse, "store " + path,
                "the file is a SQLite database but not a semap store");
  }
  const int64_t version = PragmaInt(db, path, "user_version");
  if (version != kSchemaVersion) {
    throw Error(ErrorCode::kUnsupported, "store " + path,
                "store schema version " + std::to_string(version) +
                    "; this semap reads version " +
                    std::to_string(kSchemaVersion));
  }
}

// Fault injection for the crash tests (tests/apps/store_test.sh): with
// SEMAP_STORE_CRASH_AT=POINT:N in the environment, the process kills itself
// with SIGKILL the N-th time it passes POINT: "begin" (a batch's
// transaction open), "history" (its rows written, not committed),
// "committed" (committed, its changes not yet published) or "snapshot" (a
// snapshot written, not committed).
class CrashPoint {
 public:
  CrashPoint() {
    const char* env = std::getenv("SEMAP_STORE_CRASH_AT");
    if (env == nullptr) return;
    const std::string spec = env;
    const size_t colon = spec.find(':');
    if (colon == std::string::npos) return;
    point_ = spec.substr(0, colon);
    left_ = std::strtoull(spec.c_str() + colon + 1, nullptr, 10);
  }
  void Pass(const char* point) {
    if (left_ == 0 || point_ != point) return;
    if (--left_ == 0) ::kill(::getpid(), SIGKILL);
  }

 private:
  std::string point_;
  uint64_t left_ = 0;
};

}  // namespace

// ---------------------------------------------------------------------------

class Store::Impl {
 public:
  Impl(std::string path, Db db, StoreOptions options)
      : path_(std::move(path)), db_(std::move(db)), options_(options) {}

  ~Impl() { StopPruner(); }

  void Prepare() {
    insert_batch_ = std::make_unique<Stmt>(
        db_.get(),
        "INSERT INTO batches(seq, t, updates, changes, changes_hash) "
        "VALUES(?, ?, ?, ?, ?)");
    open_ = std::make_unique<Stmt>(
        db_.get(),
        "INSERT INTO history(rel, subject, object, label, value, from_seq, "
        "t_from) VALUES(?, ?, ?, ?, ?, ?, ?)");
    close_ = std::make_unique<Stmt>(
        db_.get(),
        "UPDATE history SET to_seq = ?, t_to = ? WHERE rel = ? AND "
        "subject = ? AND object = ? AND to_seq IS NULL");
    relabel_ = std::make_unique<Stmt>(
        db_.get(),
        "UPDATE history SET to_seq = ?, t_to = ? WHERE rel = ? AND "
        "subject = ? AND object = ? AND to_seq IS NULL AND label != ?");
    for (Stmt* s : {insert_batch_.get(), open_.get(), close_.get(),
                    relabel_.get()}) {
      if (!s->prepare_error().empty()) {
        throw Error(ErrorCode::kInvalidState, "store " + path_,
                    "cannot prepare a statement: " + s->prepare_error());
      }
    }
  }

  // ---- Writing ----------------------------------------------------------

  // Appends the history of `lines` (batch `seq`, time `t`) inside the open
  // transaction. @returns an error text, or empty.
  std::string WriteHistory(const std::vector<ChangeLine>& lines, uint64_t seq,
                           std::optional<double> t) {
    const int64_t s = static_cast<int64_t>(seq);
    for (const ChangeLine& l : lines) {
      if (l.op == '-' || l.op == '~') {
        Stmt& st = l.op == '-' ? *close_ : *relabel_;
        st.Bind(1, s).Bind(2, t).Bind(3, l.rel).Bind(4, l.subject).Bind(
            5, l.object);
        if (l.op == '~') st.Bind(6, l.label);
        const int rc = st.Step();
        st.Reset();
        if (rc != SQLITE_DONE) return "history: " + Message();
        const int closed = sqlite3_changes(db_.get());
        if (l.op == '-' && closed != 1) {
          return "history: no open interval of " + FormatChangeLine(l);
        }
        if (l.op == '~' && closed == 0) continue;  // same label: same interval
      }
      if (l.op == '+' || l.op == '~') {
        open_->Bind(1, l.rel).Bind(2, l.subject).Bind(3, l.object)
            .Bind(4, l.label).Bind(5, l.value).Bind(6, s).Bind(7, t);
        const int rc = open_->Step();
        open_->Reset();
        if (rc != SQLITE_DONE) return "history: " + Message();
      }
    }
    return {};
  }

  std::string Message() const { return sqlite3_errmsg(db_.get()); }

  Expected<void> Record(const incremental::UpdateBatch& batch,
                        const incremental::ChangeSet& cs) {
    auto refuse = [&](const std::string& why) -> Expected<void> {
      ++counters_.refused;
      return ErrorInfo{ErrorCode::kInvalidState, "store " + path_,
                       "batch " + std::to_string(cs.seq) +
                           " was not recorded (" + why + "); it is refused"};
    };
    if (cs.seq != seq_ + 1) {
      return refuse("seq " + std::to_string(cs.seq) + " does not follow " +
                    std::to_string(seq_));
    }
    const double t = BatchTime(batch);
    if (sqlite3_exec(db_.get(), "BEGIN IMMEDIATE", nullptr, nullptr,
                     nullptr) != SQLITE_OK) {
      return refuse(Message());
    }
    crash_.Pass("begin");
    std::string error;
    insert_batch_->Bind(1, static_cast<int64_t>(cs.seq))
        .Bind(2, t)
        .Bind(3, incremental::WriteUpdateLines(batch))
        .Bind(4, static_cast<int64_t>(cs.changes.size()))
        .Bind(5, HashLines(cs.changes));
    if (insert_batch_->Step() != SQLITE_DONE) error = Message();
    insert_batch_->Reset();
    if (error.empty()) error = WriteHistory(cs.changes, cs.seq, t);
    if (error.empty()) crash_.Pass("history");
    if (error.empty() &&
        sqlite3_exec(db_.get(), "COMMIT", nullptr, nullptr, nullptr) !=
            SQLITE_OK) {
      error = Message();
    }
    if (!error.empty()) {
      sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
      return refuse(error);
    }
    crash_.Pass("committed");
    seq_ = cs.seq;
    last_t_ = t;
    ++counters_.batches;
    ++since_snapshot_;
    WakePruner();
    return {};
  }

  bool CheckpointDue() const {
    if (options_.snapshot_batches > 0 &&
        since_snapshot_ >= options_.snapshot_batches) {
      return true;
    }
    return options_.snapshot_seconds > 0 && since_snapshot_ > 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         snapshot_clock_)
                   .count() >= options_.snapshot_seconds;
  }

  Expected<void> RecordCheckpoint(const incremental::Checkpoint& c,
                                  const std::vector<ChangeLine>& facts) {
    since_snapshot_ = 0;
    snapshot_clock_ = std::chrono::steady_clock::now();
    std::string error;
    if (sqlite3_exec(db_.get(), "BEGIN IMMEDIATE", nullptr, nullptr,
                     nullptr) != SQLITE_OK) {
      error = Message();
    }
    if (error.empty()) {
      Stmt ins(db_.get(),
               "INSERT OR REPLACE INTO snapshots(seq, t, checkpoint, facts, "
               "facts_hash) VALUES(?, ?, ?, ?, ?)");
      ins.Bind(1, static_cast<int64_t>(c.resume.seq))
          .Bind(2, WallSeconds())
          .Bind(3, incremental::CheckpointToJson(c))
          .Bind(4, static_cast<int64_t>(facts.size()))
          .Bind(5, HashLines(facts));
      if (ins.Step() != SQLITE_DONE) error = Message();
    }
    if (error.empty()) {
      // The latest two stay: the one before guards against a bad last one.
      Stmt del(db_.get(),
               "DELETE FROM snapshots WHERE seq < (SELECT seq FROM snapshots "
               "ORDER BY seq DESC LIMIT 1 OFFSET 1)");
      if (del.Step() != SQLITE_DONE) error = Message();
    }
    if (error.empty()) crash_.Pass("snapshot");
    if (error.empty() && sqlite3_exec(db_.get(), "COMMIT", nullptr, nullptr,
                                      nullptr) != SQLITE_OK) {
      error = Message();
    }
    if (!error.empty()) {
      sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
      ++counters_.snapshot_errors;
      return ErrorInfo{ErrorCode::kInvalidState, "store " + path_,
                       "snapshot at seq " + std::to_string(c.resume.seq) +
                           " not written: " + error};
    }
    ++counters_.snapshots;
    return {};
  }

  // ---- History ----------------------------------------------------------

  std::vector<Interval> History(const HistoryQuery& q) const {
    std::string sql =
        "SELECT rel, subject, object, label, value, from_seq, to_seq, t_from, "
        "t_to FROM history WHERE 1";
    std::vector<std::string> texts;
    std::vector<double> reals;
    if (!q.rel.empty()) sql += " AND rel = ?1";
    if (!q.subject.empty()) sql += " AND subject = ?2";
    if (!q.object.empty()) sql += " AND object = ?3";
    if (q.at) sql += " AND (t_from IS NULL OR t_from <= ?4) AND (t_to IS NULL OR t_to > ?4)";
    if (q.from) sql += " AND (t_to IS NULL OR t_to > ?5)";
    if (q.to) sql += " AND (t_from IS NULL OR t_from <= ?6)";
    if (q.at_seq) sql += " AND from_seq <= ?7 AND (to_seq IS NULL OR to_seq > ?7)";
    if (q.open_only) sql += " AND to_seq IS NULL";
    sql += " ORDER BY rel, subject, object, from_seq";
    Stmt s(db_.get(), sql);
    if (!s.prepare_error().empty()) {
      throw Error(ErrorCode::kInvalidState, "store " + path_,
                  "history query: " + s.prepare_error());
    }
    if (!q.rel.empty()) s.Bind(1, q.rel);
    if (!q.subject.empty()) s.Bind(2, q.subject);
    if (!q.object.empty()) s.Bind(3, q.object);
    if (q.at) s.Bind(4, *q.at);
    if (q.from) s.Bind(5, *q.from);
    if (q.to) s.Bind(6, *q.to);
    if (q.at_seq) s.Bind(7, static_cast<int64_t>(*q.at_seq));
    std::vector<Interval> out;
    int rc;
    while ((rc = s.Step()) == SQLITE_ROW) {
      Interval i;
      i.rel = s.Text(0);
      i.subject = s.Text(1);
      i.object = s.Text(2);
      i.label = s.Text(3);
      if (!s.IsNull(4)) i.value = s.Real(4);
      i.from_seq = static_cast<uint64_t>(s.Int(5));
      if (!s.IsNull(6)) i.to_seq = static_cast<uint64_t>(s.Int(6));
      if (!s.IsNull(7)) i.t_from = s.Real(7);
      if (!s.IsNull(8)) i.t_to = s.Real(8);
      if (q.last_only && !out.empty() && out.back().rel == i.rel &&
          out.back().subject == i.subject && out.back().object == i.object) {
        out.back() = std::move(i);
        continue;
      }
      out.push_back(std::move(i));
    }
    if (rc != SQLITE_DONE) throw SqlError(path_, db_.get(), "history query");
    return out;
  }

  // ---- Retention (its own connection and thread) -------------------------

  bool HasRetention() const {
    return options_.keep_seconds > 0 || options_.keep_intervals > 0;
  }

  // One pass of the retention on `db`, in chunks; @returns intervals pruned.
  uint64_t Prune(sqlite3* db, double latest_t) {
    uint64_t pruned = 0;
    auto chunk = [&](const std::string& sql) {
      for (;;) {
        if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) !=
            SQLITE_OK) {
          return;  // busy or full: the next pass tries again
        }
        const int n = sqlite3_changes(db);
        pruned += static_cast<uint64_t>(n);
        if (n == 0 || stop_pruner_) return;
      }
    };
    if (options_.keep_seconds > 0) {
      std::ostringstream sql;
      sql.precision(17);
      sql << "DELETE FROM history WHERE id IN (SELECT id FROM history WHERE "
             "to_seq IS NOT NULL AND t_to < "
          << latest_t - options_.keep_seconds << " LIMIT 2000)";
      chunk(sql.str());
    }
    if (options_.keep_intervals > 0) {
      chunk("DELETE FROM history WHERE id IN (SELECT id FROM history WHERE "
            "to_seq IS NOT NULL ORDER BY t_to, id LIMIT MIN(2000, MAX(0, "
            "(SELECT COUNT(*) FROM history WHERE to_seq IS NOT NULL) - " +
            std::to_string(options_.keep_intervals) + ")))");
    }
    return pruned;
  }

  void StartPruner() {
    if (!HasRetention()) return;
    pruner_ = std::thread([this] {
      Db db;
      try {
        db = OpenDb(path_, SQLITE_OPEN_READWRITE);
      } catch (const Error&) {
        return;
      }
      std::unique_lock<std::mutex> lock(mu_);
      while (!stop_pruner_) {
        cv_.wait_for(lock, std::chrono::seconds(1),
                     [this] { return stop_pruner_ || prune_wanted_; });
        if (stop_pruner_) break;
        prune_wanted_ = false;
        const double latest = latest_t_;
        lock.unlock();
        const uint64_t n = Prune(db.get(), latest);
        lock.lock();
        pruned_ += n;
      }
    });
  }

  void WakePruner() {
    if (!pruner_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      prune_wanted_ = true;
      latest_t_ = last_t_;
    }
    cv_.notify_one();
  }

  void StopPruner() {
    if (!pruner_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_pruner_ = true;
    }
    cv_.notify_one();
    pruner_.join();
  }

  uint64_t PruneNow() {
    const uint64_t n = Prune(db_.get(), last_t_);
    std::lock_guard<std::mutex> lock(mu_);
    pruned_ += n;
    return n;
  }

  StoreCounters counters() const {
    StoreCounters c = counters_;
    std::lock_guard<std::mutex> lock(mu_);
    c.pruned = pruned_;
    return c;
  }

  std::string path_;
  Db db_;
  StoreOptions options_;
  SceneDescription base_;
  uint64_t seq_ = 0;
  double last_t_ = 0.0;
  uint64_t since_snapshot_ = 0;
  std::chrono::steady_clock::time_point snapshot_clock_ =
      std::chrono::steady_clock::now();
  StoreCounters counters_;
  CrashPoint crash_;
  std::unique_ptr<Stmt> insert_batch_, open_, close_, relabel_;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::thread pruner_;
  bool stop_pruner_ = false;
  bool prune_wanted_ = false;
  double latest_t_ = 0.0;
  uint64_t pruned_ = 0;
};

// ---------------------------------------------------------------------------

struct StoreAccess {
  static Store Make(std::unique_ptr<Store::Impl> impl) {
    return Store(std::move(impl));
  }
  static Store::Impl& Of(Store& s) { return *s.impl_; }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

const SceneDescription& Store::base() const { return impl_->base_; }
const std::string& Store::path() const { return impl_->path_; }
uint64_t Store::seq() const { return impl_->seq_; }
std::optional<double> Store::last_time() const {
  if (impl_->seq_ == 0) return std::nullopt;
  return impl_->last_t_;
}
Expected<void> Store::Record(const incremental::UpdateBatch& batch,
                             const incremental::ChangeSet& changes) {
  return impl_->Record(batch, changes);
}
bool Store::CheckpointDue() const { return impl_->CheckpointDue(); }
Expected<void> Store::RecordCheckpoint(const incremental::Checkpoint& c,
                                       const std::vector<ChangeLine>& facts) {
  return impl_->RecordCheckpoint(c, facts);
}
std::vector<Interval> Store::History(const HistoryQuery& query) const {
  return impl_->History(query);
}
uint64_t Store::PruneNow() { return impl_->PruneNow(); }
StoreCounters Store::counters() const { return impl_->counters(); }

// ---------------------------------------------------------------------------

namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kFileNotFound, path, "cannot open the scene file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The scene row: the scene reloaded exactly as it was first loaded.
SceneDescription LoadStoredScene(sqlite3* db, const std::string& path,
                                 double* created) {
  Stmt s(db, "SELECT source, base_dir, text, created FROM scene WHERE id = 1");
  if (!s.prepare_error().empty() || s.Step() != SQLITE_ROW) {
    throw SqlError(path, db, "reading the scene");
  }
  if (created) *created = s.Real(3);
  try {
    return LoadSceneString(s.Text(2), s.Text(1), s.Text(0));
  } catch (const Error& e) {
    throw Error(e.info().code, "store " + path,
                "the stored scene no longer loads: " + e.info().ToString());
  }
}

std::unique_ptr<Store::Impl> OpenImpl(const std::string& path,
                                      const StoreOptions& options,
                                      bool writable) {
  if (!fs::exists(path)) {
    throw Error(ErrorCode::kFileNotFound, "store " + path, "no such file");
  }
  Db db = OpenDb(path, writable ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY);
  CheckFormat(db.get(), path);
  if (writable) Configure(db.get(), path, options);
  auto impl = std::make_unique<Store::Impl>(path, std::move(db), options);
  impl->base_ = LoadStoredScene(impl->db_.get(), path, nullptr);
  if (writable) impl->Prepare();
  return impl;
}

void CheckReplayed(const std::string& path, uint64_t seq, int64_t want_hash,
                   int64_t want_count, const incremental::ChangeSet& got) {
  if (got.seq != seq || HashLines(got.changes) != want_hash ||
      static_cast<int64_t>(got.changes.size()) != want_count) {
    throw Error(ErrorCode::kInvalidState, "store " + path,
                "batch " + std::to_string(seq) +
                    " does not replay to the changes recorded for it (" +
                    std::to_string(got.changes.size()) + " changes, " +
                    std::to_string(want_count) +
                    " recorded): the scene's mesh or URDF files changed, or "
                    "the store was written by another semap");
  }
}

}  // namespace

Opened CreateStore(const std::string& path, const std::string& scene_path,
                   const StoreOptions& options) {
  if (fs::exists(path)) {
    throw Error(ErrorCode::kDuplicateName, "store " + path,
                "the file exists; reopen it with --store alone, or choose "
                "another path");
  }
  const std::string text = ReadText(scene_path);
  const std::string base_dir =
      fs::absolute(fs::path(scene_path)).parent_path().string();
  // What a reopen will load: the same text against the same directory.
  SceneDescription base = LoadSceneString(text, base_dir, scene_path);
  rules::SemanticMap map(base);
  const incremental::ChangeSet initial = map.InitialGrounding();

  Db db = OpenDb(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  try {
    Configure(db.get(), path, options);
    Exec(db.get(), path, "BEGIN IMMEDIATE");
    Exec(db.get(), path, kSchema);
    Exec(db.get(), path,
         "PRAGMA application_id=" + std::to_string(kApplicationId));
    Exec(db.get(), path,
         "PRAGMA user_version=" + std::to_string(kSchemaVersion));
    {
      Stmt s(db.get(),
             "INSERT INTO scene(id, source, base_dir, text, created) "
             "VALUES(1, ?, ?, ?, ?)");
      s.Bind(1, scene_path).Bind(2, base_dir).Bind(3, text).Bind(4,
                                                                  WallSeconds());
      if (s.Step() != SQLITE_DONE) throw SqlError(path, db.get(), "scene");
    }
    auto impl = std::make_unique<Store::Impl>(path, std::move(db), options);
    impl->Prepare();
    const std::string error =
        impl->WriteHistory(initial.changes, 0, std::nullopt);
    if (!error.empty()) {
      throw Error(ErrorCode::kInvalidState, "store " + path, error);
    }
    Exec(impl->db_.get(), path, "COMMIT");
    impl->base_ = std::move(base);
    impl->StartPruner();
    return Opened{StoreAccess::Make(std::move(impl)), std::move(map), 0, 0};
  } catch (...) {
    db.reset();
    std::error_code ec;
    fs::remove(path, ec);
    fs::remove(path + "-wal", ec);
    fs::remove(path + "-shm", ec);
    throw;
  }
}

Opened OpenStore(const std::string& path, const StoreOptions& options) {
  std::unique_ptr<Store::Impl> impl = OpenImpl(path, options, true);
  sqlite3* db = impl->db_.get();
  // The latest snapshot, if any.
  std::optional<rules::SemanticMap> map;
  uint64_t from = 0;
  {
    Stmt s(db,
           "SELECT seq, checkpoint, facts, facts_hash FROM snapshots ORDER BY "
           "seq DESC LIMIT 1");
    const int rc = s.Step();
    if (rc == SQLITE_ROW) {
      from = static_cast<uint64_t>(s.Int(0));
      const std::string where =
          "store " + path + " snapshot at seq " + std::to_string(from);
      map.emplace(incremental::CheckpointFromJson(s.Text(1), impl->base_,
                                                  where));
      const incremental::ChangeSet facts = map->InitialGrounding();
      if (HashLines(facts.changes) != s.Int(3) ||
          static_cast<int64_t>(facts.changes.size()) != s.Int(2)) {
        throw Error(ErrorCode::kInvalidState, where,
                    "the snapshot does not reproduce its " +
                        std::to_string(s.Int(2)) + " facts (" +
                        std::to_string(facts.changes.size()) +
                        " now): the scene's mesh or URDF files changed");
      }
    } else if (rc != SQLITE_DONE) {
      throw SqlError(path, db, "reading the snapshots");
    }
  }
  if (!map) map.emplace(impl->base_);
  // Every batch after it, replayed and checked.
  Stmt s(db,
         "SELECT seq, t, updates, changes, changes_hash FROM batches WHERE "
         "seq > ? ORDER BY seq");
  s.Bind(1, static_cast<int64_t>(from));
  uint64_t replayed = 0, seq = from;
  double last_t = 0.0;
  int rc;
  while ((rc = s.Step()) == SQLITE_ROW) {
    const uint64_t want = static_cast<uint64_t>(s.Int(0));
    const std::string where = "store " + path + " batch " + std::to_string(want);
    if (want != seq + 1) {
      throw Error(ErrorCode::kInvalidState, where,
                  "batch " + std::to_string(seq + 1) + " is missing");
    }
    auto batches = incremental::ParseUpdateStream(s.Text(2));
    if (!batches || batches->size() != 1) {
      throw Error(ErrorCode::kParse, where, "the recorded updates do not parse");
    }
    Expected<incremental::ChangeSet> r = map->Apply(batches->front());
    if (!r) {
      throw Error(ErrorCode::kInvalidState, where,
                  "the recorded batch is refused on replay: " +
                      r.errors().front().ToString());
    }
    CheckReplayed(path, want, s.Int(4), s.Int(3), *r);
    seq = want;
    last_t = s.Real(1);
    ++replayed;
  }
  if (rc != SQLITE_DONE) throw SqlError(path, db, "reading the batches");
  impl->seq_ = seq;
  impl->last_t_ = last_t;
  impl->since_snapshot_ = replayed;
  impl->StartPruner();
  return Opened{StoreAccess::Make(std::move(impl)), std::move(*map), replayed,
                from};
}

std::optional<double> IntervalDuration(const Interval& i,
                                       std::optional<double> now) {
  if (!i.t_from) return std::nullopt;
  if (i.t_to) return *i.t_to - *i.t_from;
  if (now) return *now - *i.t_from;
  return std::nullopt;
}

std::string IntervalToJson(const Interval& i, std::optional<double> now) {
  using nlohmann::json;
  auto opt = [](const auto& v) { return v ? json(*v) : json(); };
  json j;
  j["rel"] = i.rel;
  j["subject"] = i.subject;
  if (!i.object.empty()) j["object"] = i.object;
  if (!i.label.empty()) j["label"] = i.label;
  if (i.value) j["value"] = *i.value;
  j["from_seq"] = i.from_seq;
  j["to_seq"] = opt(i.to_seq);
  j["t_from"] = opt(i.t_from);
  j["t_to"] = opt(i.t_to);
  j["duration"] = opt(IntervalDuration(i, now));
  return j.dump();
}

HistoryQuery HistoryQueryFromJson(const std::string& text,
                                  const std::string& where) {
  using nlohmann::json;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw Error(ErrorCode::kParse, where,
                "a history request must be a JSON object");
  }
  auto bad = [&](const std::string& key, const std::string& want) {
    return Error(ErrorCode::kBadValue, where + " " + key, key + " must be " + want);
  };
  HistoryQuery q;
  int times = 0;
  for (const auto& [key, v] : j.items()) {
    if (key == "rel" || key == "subject" || key == "object") {
      if (!v.is_string()) throw bad(key, "a string");
      (key == "rel" ? q.rel : key == "subject" ? q.subject : q.object) =
          v.get<std::string>();
    } else if (key == "at") {
      if (!v.is_number()) throw bad(key, "a number (seconds)");
      q.at = v.get<double>();
      ++times;
    } else if (key == "between") {
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() ||
          !v[1].is_number()) {
        throw bad(key, "two numbers [t1, t2]");
      }
      q.from = v[0].get<double>();
      q.to = v[1].get<double>();
      ++times;
    } else if (key == "at_seq") {
      if (!v.is_number_unsigned()) throw bad(key, "a batch number");
      q.at_seq = v.get<uint64_t>();
      ++times;
    } else if (key == "open" || key == "last") {
      if (!v.is_boolean()) throw bad(key, "true or false");
      (key == "open" ? q.open_only : q.last_only) = v.get<bool>();
    } else {
      throw Error(ErrorCode::kBadValue, where,
                  "unknown key \"" + key +
                      "\" (rel, subject, object, at, between, at_seq, open, "
                      "last)");
    }
  }
  if (times > 1) {
    throw Error(ErrorCode::kBadValue, where,
                "at most one of at, between and at_seq");
  }
  return q;
}

Store OpenForReading(const std::string& path) {
  std::unique_ptr<Store::Impl> impl = OpenImpl(path, StoreOptions(), false);
  Stmt s(impl->db_.get(), "SELECT seq, t FROM batches ORDER BY seq DESC LIMIT 1");
  const int rc = s.Step();
  if (rc == SQLITE_ROW) {
    impl->seq_ = static_cast<uint64_t>(s.Int(0));
    impl->last_t_ = s.Real(1);
  } else if (rc != SQLITE_DONE) {
    throw SqlError(path, impl->db_.get(), "reading the batches");
  }
  return StoreAccess::Make(std::move(impl));
}

}  // namespace semap::store
