#include "sqlite_db.h"

#include <stdexcept>

#include "hdrive/log/log_writer.h"

namespace hdrive::log::detail {

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    stmt_ = other.stmt_;
    other.stmt_ = nullptr;
  }
  return *this;
}

Db::Db(const std::string& path, int flags, std::string_view what) : path_(path) {
  // NOMUTEX: a connection is used by one thread at a time (AsyncLogWriter holds its mutex around
  // its writer), so SQLite's per-call connection mutex is pure cost: a third of a logged row's
  // instructions in hdrive simulate.
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string reason = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("hdrive::log: " + std::string(what) + " '" + path + "': " + reason);
  }
  sqlite3_extended_result_codes(db_, 1);
}

void Db::close() {
  if (db_ == nullptr) return;
  if (sqlite3_close(db_) != SQLITE_OK) fail("closing");
  db_ = nullptr;
}

void Db::exec(const std::string& sql) {
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
    fail("executing \"" + sql.substr(0, 80) + "\"");
  }
}

Statement Db::prepare(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                         &stmt, nullptr) != SQLITE_OK) {
    fail("preparing \"" + sql.substr(0, 80) + "\"");
  }
  return Statement(stmt);
}

bool Db::step(const Statement& stmt) {
  const int rc = sqlite3_step(stmt.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail("stepping \"" + std::string(sqlite3_sql(stmt.get())).substr(0, 80) + "\"");
}

StorageFailure storage_failure(int rc) noexcept {
  switch (rc & 0xff) {  // the primary code of an extended one
    case SQLITE_FULL: return StorageFailure::disk_full;
    case SQLITE_IOERR: return StorageFailure::io_error;
    default: return StorageFailure::none;
  }
}

void Db::fail(std::string_view what) const {
  const StorageFailure failure = db_ != nullptr ? storage_failure(sqlite3_extended_errcode(db_)) : StorageFailure::none;
  std::string message = "hdrive::log: " + std::string(what) + " in '" + path_ +
                        "': " + (db_ != nullptr ? sqlite3_errmsg(db_) : "not open");
  if (failure != StorageFailure::none) throw StorageError(failure, message);
  throw std::runtime_error(message);
}

std::string quote(std::string_view name) {
  std::string quoted = "\"";
  for (const char c : name) {
    quoted += c;
    if (c == '"') quoted += '"';
  }
  return quoted + "\"";
}

int bind_text(sqlite3_stmt* stmt, int index, std::string_view text) noexcept {
  return sqlite3_bind_text64(stmt, index, text.data(), text.size(), SQLITE_TRANSIENT,
                             SQLITE_UTF8);
}

}  // namespace hdrive::log::detail
