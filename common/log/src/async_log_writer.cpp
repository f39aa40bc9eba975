#include "hdrive/log/async_log_writer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hdrive::log {

namespace {

constexpr ColumnType kGapColumns[] = {ColumnType::real, ColumnType::integer, ColumnType::integer};

std::vector<ColumnType> column_types(const TableSpec& spec) {
  std::vector<ColumnType> types;
  for (const ColumnSpec& c : spec.columns) types.push_back(c.type);
  return types;
}

void append_json_string(std::string& out, std::string_view text) {
  out += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  out += '"';
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace

struct AsyncLogWriter::Impl {
  struct Channel {
    Channel(const TableSpec& spec, TableHandle h, std::size_t rows, std::size_t gap_rows)
        : handle(h), name(spec.name), rows_ring(column_types(spec), rows), gaps(kGapColumns, gap_rows),
          seq_column(log::seq_column(spec)) {}
    /// Counts a row taken from the ring after a storage failure.
    void discard(std::span<const Value> row) {
      if (discarded++ == 0) first_discarded = row_mark(row, seq_column);
    }
    TableHandle handle;
    std::string name;
    RowRing rows_ring;
    RowRing gaps;
    std::optional<std::size_t> seq_column;
    // Background thread only (or under the mutex).
    std::uint64_t discarded = 0;
    std::optional<RowMark> first_discarded;
    // Snapshots for any thread.
    std::atomic<std::uint64_t> committed{0};
    std::atomic<std::uint64_t> lost{0};
  };

  Impl(const std::string& path, const AsyncOptions& opts)
      : options(opts), writer(path, opts.writer), reserve_path(path + "-reserve") {
    if (options.loss_reserve_bytes == 0) return;
    // Written, not sparse, so the filesystem holds the blocks; without room there is no reserve.
    if (std::FILE* f = std::fopen(reserve_path.c_str(), "wb")) {
      const std::vector<char> zeros(options.loss_reserve_bytes, 0);
      const bool ok = std::fwrite(zeros.data(), 1, zeros.size(), f) == zeros.size();
      if (std::fclose(f) != 0 || !ok) release_reserve();
    }
  }

  ~Impl() { release_reserve(); }

  void release_reserve() noexcept { std::remove(reserve_path.c_str()); }

  /// Moves every queued row and gap into the writer; returns how many. Caller holds mutex.
  std::size_t drain() {
    std::size_t moved = 0;
    std::array<Value, kMaxColumns> cells;
    for (const std::unique_ptr<Channel>& channel : channels) {
      // A row handed to the writer is its to count (committed or lost) even when append throws.
      for (std::span<const Value> row = channel->rows_ring.front(cells); !row.empty();
           row = channel->rows_ring.front(cells)) {
        ++moved;
        if (failed()) {
          channel->discard(row);
        } else {
          try {
            writer.append(channel->handle, row);
          } catch (...) {
            channel->rows_ring.pop();
            throw;
          }
        }
        channel->rows_ring.pop();
      }
      for (std::span<const Value> gap = channel->gaps.front(cells); !gap.empty();
           gap = channel->gaps.front(cells)) {
        ++moved;
        if (failed()) {
          ++gaps_discarded;
        } else {
          try {
            writer.record_gap(channel->name, std::get<double>(gap[0]), std::get<std::int64_t>(gap[1]),
                              std::get<std::int64_t>(gap[2]));
          } catch (...) {
            channel->gaps.pop();
            throw;
          }
        }
        channel->gaps.pop();
      }
    }
    publish();
    return moved;
  }

  bool failed() const noexcept { return failure.load(std::memory_order_relaxed) != StorageFailure::none; }

  /// Updates the snapshots other threads read. Caller holds mutex.
  void publish() {
    for (const std::unique_ptr<Channel>& c : channels) {
      const TableCounts counts = writer.counts(c->handle);
      c->committed.store(counts.committed, std::memory_order_relaxed);
      c->lost.store(counts.lost + c->discarded, std::memory_order_relaxed);
    }
    written.store(writer.rows_written(), std::memory_order_relaxed);
  }

  /// From the first storage failure on, rows are discarded and counted. Caller holds mutex.
  void storage_failed(const StorageError& e) {
    if (!failed()) {
      failure_text = e.what();
      failure.store(e.kind(), std::memory_order_relaxed);
    }
    publish();
  }

  /// _meta("storage_loss"), see docs/log-format.md. Caller holds mutex.
  std::string loss_json() const {
    std::string out = "{\"cause\": ";
    append_json_string(out, storage_failure_name(failure.load(std::memory_order_relaxed)));
    out += ", \"error\": ";
    append_json_string(out, failure_text);
    std::uint64_t rows_lost = 0;
    std::string tables;
    for (const std::unique_ptr<Channel>& c : channels) {
      const TableCounts counts = writer.counts(c->handle);
      const std::uint64_t lost = counts.lost + c->discarded;
      rows_lost += lost;
      // Rows flow in order: those rolled back precede those discarded afterwards.
      const std::optional<RowMark> first = counts.first_lost ? counts.first_lost : c->first_discarded;
      tables += tables.empty() ? "" : ", ";
      append_json_string(tables, c->name);
      tables += ": {\"committed\": " + std::to_string(counts.committed) + ", \"lost\": " + std::to_string(lost) +
                ", \"first_lost_seq\": " + (first && first->seq ? std::to_string(*first->seq) : "null") +
                ", \"first_lost_t\": " + (first ? json_number(first->t) : "null") + "}";
    }
    out += ", \"rows_lost\": " + std::to_string(rows_lost);
    out += ", \"gaps_lost\": " + std::to_string(writer.gap_counts().lost + gaps_discarded);
    out += ", \"tables\": {" + tables + "}}";
    return out;
  }

  void run() {
    std::unique_lock lock(mutex);
    while (!stopping) {
      try {
        if (drain() == 0) wake.wait_for(lock, options.drain_period);
      } catch (const StorageError& e) {
        storage_failed(e);  // keep draining: the producers' rings must not fill
      } catch (...) {
        error = std::current_exception();
        return;
      }
    }
  }

  Channel* channel(TableHandle table) const noexcept {
    return table.index < channels.size() ? channels[table.index].get() : nullptr;
  }

  AsyncOptions options;
  LogWriter writer;
  std::string reserve_path;
  std::vector<std::unique_ptr<Channel>> channels;  // fixed once start() was called
  std::mutex mutex;                                // guards writer, stopping, error
  std::condition_variable wake;
  bool stopping = false;
  bool started = false;
  bool closed = false;
  std::exception_ptr error;
  std::thread thread;
  std::atomic<std::uint64_t> written{0};
  std::atomic<StorageFailure> failure{StorageFailure::none};
  std::string failure_text;           // guarded by mutex
  std::uint64_t gaps_discarded = 0;   // guarded by mutex
  std::atomic<bool> loss_recorded{false};
};

AsyncLogWriter::AsyncLogWriter(const std::string& path, AsyncOptions options)
    : impl_(std::make_unique<Impl>(path, options)) {}

AsyncLogWriter::~AsyncLogWriter() {
  try {
    stop();
  } catch (...) {  // a destructor must not throw; stop() reports errors to callers who ask
  }
}

TableHandle AsyncLogWriter::add_table(const TableSpec& spec, std::size_t ring_rows) {
  std::lock_guard lock(impl_->mutex);
  if (impl_->started || impl_->closed) {
    throw std::logic_error("hdrive::log: add_table('" + spec.name + "') after start()");
  }
  const TableHandle handle = impl_->writer.add_table(spec);
  impl_->channels.push_back(std::make_unique<Impl::Channel>(
      spec, handle, ring_rows != 0 ? ring_rows : impl_->options.ring_rows,
      impl_->options.gap_rows));
  return TableHandle{impl_->channels.size() - 1};
}

namespace {
/// Runs `write` on the writer under the lock; a storage failure is recorded, not thrown.
template <typename Impl, typename Write>
bool guarded_write(Impl& impl, Write write) {
  std::lock_guard lock(impl.mutex);
  try {
    write(impl.writer);
    return true;
  } catch (const StorageError& e) {
    impl.storage_failed(e);
    return false;
  }
}
}  // namespace

bool AsyncLogWriter::set_meta(std::string_view key, std::string_view value) {
  return guarded_write(*impl_, [&](LogWriter& w) { w.set_meta(key, value); });
}

bool AsyncLogWriter::add_codes(std::string_view table, std::span<const LogWriter::Code> codes) {
  return guarded_write(*impl_, [&](LogWriter& w) { w.add_codes(table, codes); });
}

void AsyncLogWriter::start() {
  std::lock_guard lock(impl_->mutex);
  if (impl_->started || impl_->closed) return;
  impl_->started = true;
  impl_->thread = std::thread([this] { impl_->run(); });
}

PushStatus AsyncLogWriter::push(TableHandle table, std::span<const Value> row) noexcept {
  Impl::Channel* channel = impl_->channel(table);
  return channel != nullptr ? channel->rows_ring.push(row) : PushStatus::bad_row;
}

PushStatus AsyncLogWriter::push(TableHandle table, std::span<const double> row) noexcept {
  Impl::Channel* channel = impl_->channel(table);
  return channel != nullptr ? channel->rows_ring.push(row) : PushStatus::bad_row;
}

PushStatus AsyncLogWriter::push_gap(TableHandle table, double t, std::int64_t expected_seq,
                                    std::int64_t received_seq) noexcept {
  Impl::Channel* channel = impl_->channel(table);
  if (channel == nullptr) return PushStatus::bad_row;
  const Value gap[] = {t, expected_seq, received_seq};
  return channel->gaps.push(gap);
}

void AsyncLogWriter::stop() {
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->closed) return;
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
  std::lock_guard lock(impl_->mutex);
  impl_->closed = true;
  if (impl_->error) std::rethrow_exception(impl_->error);
  try {
    impl_->drain();
    impl_->writer.flush();
  } catch (const StorageError& e) {
    impl_->storage_failed(e);
    impl_->drain();  // discards what is left
  }
  impl_->release_reserve();
  if (impl_->failed()) {
    // One small row, in the room the reserve gave back (unless another writer took it first).
    try {
      impl_->writer.set_meta("storage_loss", impl_->loss_json());
      impl_->loss_recorded.store(true);
    } catch (const StorageError&) {
    }
  }
  try {
    impl_->writer.close();
  } catch (const StorageError& e) {
    impl_->storage_failed(e);
  }
  impl_->publish();
}

std::uint64_t AsyncLogWriter::dropped(TableHandle table) const noexcept {
  const Impl::Channel* channel = impl_->channel(table);
  return channel != nullptr ? channel->rows_ring.dropped() + channel->gaps.dropped() : 0;
}

std::uint64_t AsyncLogWriter::dropped() const noexcept {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < impl_->channels.size(); ++i) total += dropped(TableHandle{i});
  return total;
}

double AsyncLogWriter::fullest_ring() const noexcept {
  double fill = 0.0;
  for (const std::unique_ptr<Impl::Channel>& c : impl_->channels) {
    fill = std::max(fill, static_cast<double>(c->rows_ring.size()) / static_cast<double>(c->rows_ring.capacity()));
  }
  return fill;
}

std::uint64_t AsyncLogWriter::rows_written() const noexcept {
  return impl_->written.load(std::memory_order_relaxed);
}

StorageFailure AsyncLogWriter::failure() const noexcept { return impl_->failure.load(std::memory_order_relaxed); }

std::string AsyncLogWriter::failure_message() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->failure_text;
}

std::uint64_t AsyncLogWriter::committed(TableHandle table) const noexcept {
  const Impl::Channel* channel = impl_->channel(table);
  return channel != nullptr ? channel->committed.load(std::memory_order_relaxed) : 0;
}

std::uint64_t AsyncLogWriter::lost(TableHandle table) const noexcept {
  const Impl::Channel* channel = impl_->channel(table);
  return channel != nullptr ? channel->lost.load(std::memory_order_relaxed) : 0;
}

std::uint64_t AsyncLogWriter::lost() const noexcept {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < impl_->channels.size(); ++i) total += lost(TableHandle{i});
  return total;
}

std::string AsyncLogWriter::loss_json() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->loss_json();
}

bool AsyncLogWriter::loss_recorded() const noexcept { return impl_->loss_recorded.load(); }

}  // namespace hdrive::log
