// AsyncLogWriter: the logger service's writer. Producers (DDS reader threads, a loop) push rows
// into one preallocated lock-free SPSC ring per table; a background thread drains the rings into
// a LogWriter in batches. push never allocates, locks, blocks or throws: a full ring drops the
// row and counts it.
//
// A storage failure (disk full, I/O error: LogWriter's StorageError) does not stop the thread:
// the file keeps every row committed before it, and from then on the thread keeps draining the
// rings but discards the rows, counting them lost per table (no retry: a resumed log would hold
// rows after a hole with no record of the state in between). failure() tells any thread at once;
// stop() records the extent in _meta("storage_loss"), in room a reserve file gives back, if the
// file still takes that one row (docs/log-format.md "Storage failures").
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "hdrive/log/log_writer.h"
#include "hdrive/log/row_ring.h"
#include "hdrive/log/table_spec.h"
#include "hdrive/log/value.h"

namespace hdrive::log {

struct AsyncOptions {
  WriterOptions writer{};
  /// Rows each table's ring holds unless add_table says otherwise. Size it for the table's rate
  /// times the longest writer stall to be absorbed (e.g. 4 kHz x 4 s = 16384).
  std::size_t ring_rows = 16384;
  /// Sequence gaps each table's gap ring holds.
  std::size_t gap_rows = 256;
  /// How long the background thread sleeps when every ring was empty [s].
  std::chrono::duration<double> drain_period{0.005};
  /// Size of `<path>-reserve`, a file held while the log is open and deleted on a storage
  /// failure to make room for the loss record (0: none). Removed by stop().
  std::size_t loss_reserve_bytes = 64 * 1024;
};

class AsyncLogWriter {
 public:
  /// Creates the file (see LogWriter); throws std::runtime_error naming path on failure.
  explicit AsyncLogWriter(const std::string& path, AsyncOptions options = {});
  AsyncLogWriter(const AsyncLogWriter&) = delete;
  AsyncLogWriter& operator=(const AsyncLogWriter&) = delete;
  /// stop(), swallowing errors.
  ~AsyncLogWriter();

  /// Creates the table and its rings (ring_rows 0: options.ring_rows). Only before start();
  /// throws std::logic_error afterwards, std::invalid_argument for a bad spec.
  TableHandle add_table(const TableSpec& spec, std::size_t ring_rows = 0);
  /// Sets a _meta entry. Any time before stop() (takes a lock: not for the real-time path).
  /// Returns false if a storage failure kept it out of the file (see failure()).
  bool set_meta(std::string_view key, std::string_view value);
  /// LogWriter::add_codes, before start(). Returns false on a storage failure.
  bool add_codes(std::string_view table, std::span<const LogWriter::Code> codes);

  /// Starts the background thread. Rows pushed before start() wait in their rings.
  void start();

  /// Producer side, at most one thread per table. See RowRing::push.
  PushStatus push(TableHandle table, std::span<const Value> row) noexcept;
  PushStatus push(TableHandle table, std::span<const double> row) noexcept;
  /// Producer side: records a sequence gap of table (into _gaps), same thread as its rows.
  PushStatus push_gap(TableHandle table, double t, std::int64_t expected_seq,
                      std::int64_t received_seq) noexcept;

  /// Stops the background thread, drains every ring into the file, closes it (idempotent).
  /// Stop the producers first: rows pushed after the final drain are lost. After a storage
  /// failure it writes the loss record (loss_recorded()) and does not throw; it rethrows any
  /// other error the background thread met (the file then holds every row committed before it).
  void stop();

  /// Rows (and gaps) of table dropped because its ring was full.
  std::uint64_t dropped(TableHandle table) const noexcept;
  /// Sum of dropped() over every table.
  std::uint64_t dropped() const noexcept;
  /// How full the fullest table ring is, 0..1 (a snapshot, any thread): near 1 the next rows of
  /// that table would be dropped.
  double fullest_ring() const noexcept;
  /// Rows written to the file so far (updated by the background thread).
  std::uint64_t rows_written() const noexcept;

  /// The first storage failure met, none so far (lock-free, any thread).
  StorageFailure failure() const noexcept;
  /// SQLite's message for it, naming the file ("" without a failure).
  std::string failure_message() const;
  /// Rows of table committed to the file / lost to the storage failure (snapshots updated by
  /// the background thread after each batch, final after stop()). Every row pushed with ok is
  /// eventually one or the other.
  std::uint64_t committed(TableHandle table) const noexcept;
  std::uint64_t lost(TableHandle table) const noexcept;
  /// Sum of lost() over every table.
  std::uint64_t lost() const noexcept;
  /// The loss as one JSON object (the value of _meta "storage_loss", see docs/log-format.md);
  /// final after stop().
  std::string loss_json() const;
  /// After stop(): whether _meta("storage_loss") made it into the file.
  bool loss_recorded() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hdrive::log
