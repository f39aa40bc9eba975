// Direct tables (WriterOptions::direct_pages): a numeric table's rows encoded by hdrive straight
// into SQLite table B-tree pages (https://www.sqlite.org/fileformat2.html), the same records the
// INSERT path stores, so no statement, bind or VDBE step is spent per row. SQLite still creates
// the file, its schema and every other table; the full leaf pages wait in a side file while the
// run goes on, and close() appends them to the file SQLite closed, builds the interior pages and
// puts each tree's top page on the table's (empty) root page.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hdrive/log/table_spec.h"
#include "hdrive/log/value.h"

namespace hdrive::log::detail {

/// The full leaf pages of a writer's direct tables in the order they filled, in an unlinked side
/// file next to the log (written in large chunks), so a long run's log does not wait in memory.
class PageSpill {
 public:
  /// Creates `<path>-pages` and unlinks it at once (throws std::runtime_error naming it).
  PageSpill(const std::string& path, std::size_t page_size);
  PageSpill(const PageSpill&) = delete;
  PageSpill& operator=(const PageSpill&) = delete;
  ~PageSpill();

  /// Adds one page; returns its index among the spilled pages (throws StorageError on a failed write).
  std::uint32_t add(std::span<const std::byte> page);
  [[nodiscard]] std::uint32_t pages() const noexcept { return pages_; }
  /// Copies every page, in order, into fd from byte offset `at` (throws StorageError).
  void copy_to(int fd, std::uint64_t at);

 private:
  void write_buffer();

  std::string path_;
  std::size_t page_size_;
  int fd_ = -1;
  std::vector<std::byte> buffer_;  // pages not yet in the side file
  std::size_t buffered_ = 0;
  std::uint32_t pages_ = 0;
};

/// One direct table: its current leaf page and where its full leaves went.
class TablePages {
 public:
  /// root: the table's root page in the file (SQLite's empty leaf, replaced at close).
  TablePages(const TableSpec& spec, std::uint32_t root, std::size_t page_size);

  /// Appends one row with the next rowid, encoded as SQLite's INSERT encodes it into the column's
  /// affinity (NaN as NULL, an integral double as an integer, which a REAL column reads back as
  /// REAL). row has one cell per column; no TEXT.
  void append(std::span<const double> row, PageSpill& spill);
  void append(std::span<const Value> row, PageSpill& spill);

  [[nodiscard]] std::uint32_t root() const noexcept { return root_; }
  [[nodiscard]] std::uint64_t rows() const noexcept { return rowid_; }

  /// A page of the tree below the root: its page number (or spill index) and its largest rowid.
  struct Child {
    std::uint32_t page;
    std::uint64_t max_rowid;
  };
  /// Writes the table's tree into fd, whose spilled pages start at page `first_spilled`; new
  /// pages are numbered from `next_page` on (advanced). Throws StorageError.
  void finish(int fd, std::uint32_t first_spilled, std::uint32_t& next_page, const std::string& path);

 private:
  template <typename Cell>
  void append_row(std::span<const Cell> row, PageSpill& spill);
  void put_double(double r, bool real_column);
  void put_integer(std::int64_t i, bool real_column);
  void place(const std::byte* cell, std::size_t size, PageSpill& spill);
  void seal_leaf();

  std::vector<bool> real_;  // per column: REAL affinity (else INTEGER)
  std::uint32_t root_;
  std::size_t page_size_;
  std::uint64_t rowid_ = 0;
  std::vector<std::byte> leaf_;  // the current leaf page
  std::size_t cells_ = 0;
  std::size_t content_ = 0;  // start of the leaf's cell content area
  std::vector<Child> spilled_;  // full leaves: spill index, largest rowid
  // The record being encoded: serial types and body.
  std::byte types_[kMaxColumns]{};
  std::size_t ntypes_ = 0;
  std::byte body_[kMaxColumns * 8]{};
  std::size_t nbody_ = 0;
};

/// Appends the spilled pages and every table's tree to the SQLite file at path, whose connection
/// is closed, and sets the header's page count. Throws StorageError or std::runtime_error.
void write_table_pages(const std::string& path, std::size_t page_size, PageSpill& spill,
                       std::span<TablePages* const> tables);

}  // namespace hdrive::log::detail
