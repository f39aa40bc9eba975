#include "hdrive/log/async_log_writer.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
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

}  // namespace

struct AsyncLogWriter::Impl {
  struct Channel {
    Channel(const TableSpec& spec, TableHandle h, std::size_t rows, std::size_t gap_rows)
        : handle(h), name(spec.name), rows_ring(column_types(spec), rows), gaps(kGapColumns, gap_rows) {}
    TableHandle handle;
    std::string name;
    RowRing rows_ring;
    RowRing gaps;
  };

  Impl(const std::string& path, const AsyncOptions& opts) : options(opts), writer(path, opts.writer) {}

  /// Moves every queued row and gap into the writer; returns how many. Caller holds mutex.
  std::size_t drain() {
    std::size_t moved = 0;
    std::array<Value, kMaxColumns> cells;
    for (const std::unique_ptr<Channel>& channel : channels) {
      for (std::span<const Value> row = channel->rows_ring.front(cells); !row.empty();
           row = channel->rows_ring.front(cells)) {
        writer.append(channel->handle, row);
        channel->rows_ring.pop();
        ++moved;
      }
      for (std::span<const Value> gap = channel->gaps.front(cells); !gap.empty();
           gap = channel->gaps.front(cells)) {
        writer.record_gap(channel->name, std::get<double>(gap[0]), std::get<std::int64_t>(gap[1]),
                          std::get<std::int64_t>(gap[2]));
        channel->gaps.pop();
        ++moved;
      }
    }
    written.store(writer.rows_written(), std::memory_order_relaxed);
    return moved;
  }

  void run() {
    std::unique_lock lock(mutex);
    while (!stopping) {
      try {
        if (drain() == 0) wake.wait_for(lock, options.drain_period);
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
  std::vector<std::unique_ptr<Channel>> channels;  // fixed once start() was called
  std::mutex mutex;                                // guards writer, stopping, error
  std::condition_variable wake;
  bool stopping = false;
  bool started = false;
  bool closed = false;
  std::exception_ptr error;
  std::thread thread;
  std::atomic<std::uint64_t> written{0};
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

void AsyncLogWriter::set_meta(std::string_view key, std::string_view value) {
  std::lock_guard lock(impl_->mutex);
  impl_->writer.set_meta(key, value);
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
  impl_->drain();
  impl_->writer.close();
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

}  // namespace hdrive::log
