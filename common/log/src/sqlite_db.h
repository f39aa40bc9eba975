// Private RAII wrappers around the SQLite C API shared by LogWriter and LogReader.
// Every failure throws std::runtime_error naming the file and SQLite's message (a StorageError
// for SQLITE_FULL and SQLITE_IOERR).
#pragma once

#include <sqlite3.h>

#include <string>
#include <string_view>

#include "hdrive/log/log_writer.h"

namespace hdrive::log::detail {

/// The storage failure an SQLite result code (primary or extended) means, none for any other.
StorageFailure storage_failure(int rc) noexcept;

/// One prepared statement; finalized on destruction.
class Statement {
 public:
  Statement() = default;
  Statement(sqlite3_stmt* stmt) noexcept : stmt_(stmt) {}
  Statement(Statement&& other) noexcept : stmt_(other.stmt_) { other.stmt_ = nullptr; }
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  sqlite3_stmt* get() const noexcept { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

/// One database connection; closed on destruction.
class Db {
 public:
  /// Opens path with the sqlite3_open_v2 flags; throws "<what> '<path>': <reason>" on failure.
  Db(const std::string& path, int flags, std::string_view what);
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  ~Db() { close(); }

  /// Closes the connection (idempotent); throws if SQLite refuses.
  void close();
  bool is_open() const noexcept { return db_ != nullptr; }

  void exec(const std::string& sql);
  Statement prepare(const std::string& sql);
  /// Steps stmt once; returns true for a row, false when done; throws on error.
  bool step(const Statement& stmt);

  /// Throws std::runtime_error("hdrive::log: <what> in '<path>': <sqlite message>"), a
  /// StorageError if the connection's last error is a storage failure.
  [[noreturn]] void fail(std::string_view what) const;

  const std::string& path() const noexcept { return path_; }
  sqlite3* get() const noexcept { return db_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

/// "name" quoted as an SQL identifier (names are validated identifiers; quoting guards keywords).
std::string quote(std::string_view name);

/// Binds text, copied by SQLite (SQLITE_TRANSIENT).
int bind_text(sqlite3_stmt* stmt, int index, std::string_view text) noexcept;

}  // namespace hdrive::log::detail
