#include "table_pages.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "hdrive/log/log_writer.h"

namespace hdrive::log::detail {

namespace {

constexpr std::size_t kSpillChunkPages = 256;  // 1 MiB writes at 4 KiB pages
constexpr std::byte kLeafTable{0x0d};
constexpr std::byte kInteriorTable{0x05};

[[noreturn]] void fail_io(const std::string& what, const std::string& path) {
  const int e = errno;
  const StorageFailure kind = (e == ENOSPC || e == EDQUOT) ? StorageFailure::disk_full : StorageFailure::io_error;
  throw StorageError(kind, "hdrive::log: " + what + " '" + path + "': " + std::strerror(e));
}

void write_all(int fd, const std::byte* data, std::size_t size, std::uint64_t at, const std::string& path) {
  while (size > 0) {
    const ssize_t n = ::pwrite(fd, data, size, static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      fail_io("writing table pages of", path);
    }
    data += n;
    size -= static_cast<std::size_t>(n);
    at += static_cast<std::uint64_t>(n);
  }
}

/// The low `bytes` (1-8) bytes of v, big-endian.
inline void put_be(std::byte* at, std::uint64_t v, std::size_t bytes) noexcept {
  const std::uint64_t be = __builtin_bswap64(v << (8 * (8 - bytes)));
  std::memcpy(at, &be, bytes);
}

std::uint64_t get_be(const std::byte* at, std::size_t bytes) noexcept {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | std::to_integer<std::uint64_t>(at[i]);
  return v;
}

/// SQLite's varint (1-9 bytes, big-endian 7-bit groups, the ninth byte whole); returns its length.
std::size_t put_varint(std::byte* at, std::uint64_t v) noexcept {
  if (v > 0x00ffffffffffffffULL) {
    at[8] = static_cast<std::byte>(v);
    v >>= 8;
    for (int i = 7; i >= 0; --i) {
      at[i] = static_cast<std::byte>((v & 0x7f) | 0x80);
      v >>= 7;
    }
    return 9;
  }
  std::byte tmp[9];
  std::size_t n = 0;
  do {
    tmp[n++] = static_cast<std::byte>((v & 0x7f) | 0x80);
    v >>= 7;
  } while (v != 0);
  tmp[0] &= std::byte{0x7f};
  for (std::size_t i = 0; i < n; ++i) at[i] = tmp[n - 1 - i];
  return n;
}

std::size_t varint_size(std::uint64_t v) noexcept {
  std::byte tmp[9];
  return put_varint(tmp, v);
}

/// SQLite's doubleToInt64: saturating at the int64 range.
std::int64_t double_to_int64(double r) noexcept {
  constexpr std::int64_t max = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t min = std::numeric_limits<std::int64_t>::min();
  if (r <= static_cast<double>(min)) return min;
  if (r >= static_cast<double>(max)) return max;
  return static_cast<std::int64_t>(r);
}

}  // namespace

// ------------------------------------------------------------------ PageSpill

PageSpill::PageSpill(const std::string& path, std::size_t page_size)
    : path_(path + "-pages"), page_size_(page_size), buffer_(kSpillChunkPages * page_size) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd_ < 0) throw std::runtime_error("hdrive::log: cannot create '" + path_ + "': " + std::strerror(errno));
  ::unlink(path_.c_str());  // nothing to clean up after a crash
}

PageSpill::~PageSpill() {
  if (fd_ >= 0) ::close(fd_);
}

void PageSpill::write_buffer() {
  if (buffered_ == 0) return;
  const std::uint64_t at = static_cast<std::uint64_t>(pages_ - buffered_) * page_size_;
  write_all(fd_, buffer_.data(), buffered_ * page_size_, at, path_);
  buffered_ = 0;
}

std::uint32_t PageSpill::add(std::span<const std::byte> page) {
  if (buffered_ == kSpillChunkPages) write_buffer();
  std::memcpy(buffer_.data() + buffered_ * page_size_, page.data(), page_size_);
  ++buffered_;
  return pages_++;
}

void PageSpill::copy_to(int fd, std::uint64_t at) {
  write_buffer();
  std::uint64_t left = static_cast<std::uint64_t>(pages_) * page_size_;
  loff_t in = 0;
  auto out = static_cast<loff_t>(at);
  while (left > 0) {  // in the kernel, without a trip through user space
    const ssize_t n = ::copy_file_range(fd_, &in, fd, &out, left, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    left -= static_cast<std::uint64_t>(n);
  }
  while (left > 0) {  // file systems without copy_file_range
    const std::size_t chunk = std::min<std::uint64_t>(left, buffer_.size());
    const ssize_t n = ::pread(fd_, buffer_.data(), chunk, in);
    if (n <= 0) {
      if (n == 0) errno = EIO;
      fail_io("reading table pages of", path_);
    }
    write_all(fd, buffer_.data(), static_cast<std::size_t>(n), static_cast<std::uint64_t>(out), path_);
    in += n;
    out += n;
    left -= static_cast<std::uint64_t>(n);
  }
}

// ------------------------------------------------------------------ TablePages

TablePages::TablePages(const TableSpec& spec, std::uint32_t root, std::size_t page_size)
    : root_(root), page_size_(page_size), leaf_(page_size), content_(page_size) {
  for (const ColumnSpec& c : spec.columns) {
    if (c.type == ColumnType::text) throw std::invalid_argument("hdrive::log: direct table '" + spec.name + "' has TEXT columns");
    real_.push_back(c.type == ColumnType::real);
  }
}

// sqlite3VdbeSerialType for an integer; a REAL column's integer (MEM_IntReal) that needs 8 bytes
// is stored as the double it came from.
inline void TablePages::put_integer(std::int64_t i, bool real_column) {
  const std::uint64_t u = i < 0 ? ~static_cast<std::uint64_t>(i) : static_cast<std::uint64_t>(i);
  std::size_t len = 0;
  std::uint8_t type = 0;
  if (u <= 127) {
    if ((i & 1) == i) {
      types_[ntypes_++] = static_cast<std::byte>(8 + i);  // the constants 0 and 1, no body
      return;
    }
    type = 1, len = 1;
  } else if (u <= 32767) {
    type = 2, len = 2;
  } else if (u <= 8388607) {
    type = 3, len = 3;
  } else if (u <= 2147483647) {
    type = 4, len = 4;
  } else if (u <= 0x00007fffffffffffULL) {
    type = 5, len = 6;
  } else if (real_column) {
    types_[ntypes_++] = std::byte{7};
    put_be(body_ + nbody_, std::bit_cast<std::uint64_t>(static_cast<double>(i)), 8);
    nbody_ += 8;
    return;
  } else {
    type = 6, len = 8;
  }
  types_[ntypes_++] = static_cast<std::byte>(type);
  put_be(body_ + nbody_, static_cast<std::uint64_t>(i), len);
  nbody_ += len;
}

// The column's affinity applied to a bound double (applyAffinity, sqlite3VdbeIntegerAffinity):
// an integral value strictly inside the int64 range becomes that integer.
inline void TablePages::put_double(double r, bool real_column) {
  if (std::isnan(r)) {
    types_[ntypes_++] = std::byte{0};  // NULL, as the INSERT path binds NaN
    return;
  }
  const std::int64_t ix = double_to_int64(r);
  if (r == static_cast<double>(ix) && ix > std::numeric_limits<std::int64_t>::min() &&
      ix < std::numeric_limits<std::int64_t>::max()) {
    put_integer(ix, real_column);
    return;
  }
  types_[ntypes_++] = std::byte{7};
  put_be(body_ + nbody_, std::bit_cast<std::uint64_t>(r), 8);
  nbody_ += 8;
}

void TablePages::append(std::span<const double> row, PageSpill& spill) { append_row(row, spill); }
void TablePages::append(std::span<const Value> row, PageSpill& spill) { append_row(row, spill); }

template <typename Cell>
void TablePages::append_row(std::span<const Cell> row, PageSpill& spill) {
  ntypes_ = nbody_ = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if constexpr (std::is_same_v<Cell, double>) {
      put_double(row[i], real_[i]);
    } else if (const double* d = std::get_if<double>(&row[i])) {
      put_double(*d, real_[i]);
    } else {
      put_integer(std::get<std::int64_t>(row[i]), real_[i]);
    }
  }
  // Cell: payload size, rowid, record (header size, serial types, body). With at most 32
  // columns the header is under 128 bytes and every serial type one byte, and a record (at most
  // 289 bytes) always fits in a leaf without overflow pages.
  std::byte cell[9 + 9 + 1 + sizeof types_ + sizeof body_];
  const std::size_t header = 1 + ntypes_;
  const std::size_t payload = header + nbody_;
  std::size_t n = put_varint(cell, payload);
  n += put_varint(cell + n, ++rowid_);
  cell[n++] = static_cast<std::byte>(header);
  std::memcpy(cell + n, types_, ntypes_);
  n += ntypes_;
  std::memcpy(cell + n, body_, nbody_);
  n += nbody_;
  place(cell, n, spill);
}

void TablePages::seal_leaf() {
  leaf_[0] = kLeafTable;
  put_be(&leaf_[1], 0, 2);  // no freeblock
  put_be(&leaf_[3], cells_, 2);
  put_be(&leaf_[5], content_, 2);
  leaf_[7] = std::byte{0};  // no fragmented bytes
}

void TablePages::place(const std::byte* cell, std::size_t size, PageSpill& spill) {
  if (8 + 2 * (cells_ + 1) + size > content_) {  // full: a leaf holds only whole rows
    seal_leaf();
    spilled_.push_back({spill.add(leaf_), rowid_ - 1});
    std::fill(leaf_.begin(), leaf_.end(), std::byte{0});
    cells_ = 0;
    content_ = page_size_;
  }
  content_ -= size;
  std::memcpy(&leaf_[content_], cell, size);
  put_be(&leaf_[8 + 2 * cells_], content_, 2);
  ++cells_;
}

void TablePages::finish(int fd, std::uint32_t first_spilled, std::uint32_t& next_page, const std::string& path) {
  if (rowid_ == 0) return;  // SQLite's empty root leaf stays
  seal_leaf();
  const auto page_offset = [&](std::uint32_t page) { return static_cast<std::uint64_t>(page - 1) * page_size_; };
  if (spilled_.empty()) {  // one leaf: it is the root
    write_all(fd, leaf_.data(), page_size_, page_offset(root_), path);
    return;
  }
  // The current leaf is never empty here (a leaf is spilled only when the next row starts a new
  // one), so the root has at least two children.
  std::vector<Child> level;
  level.reserve(spilled_.size() + 1);
  for (const Child& c : spilled_) level.push_back({first_spilled + c.page, c.max_rowid});
  level.push_back({next_page, rowid_});
  write_all(fd, leaf_.data(), page_size_, page_offset(next_page++), path);
  std::vector<std::byte> page(page_size_);
  // Interior page: 12-byte header with the right-most child; a cell (4-byte child, varint key,
  // the child's largest rowid) per other child, packed left to right.
  const auto cell_size = [](const Child& c) { return 2 + 4 + varint_size(c.max_rowid); };  // with its pointer
  const auto fits = [&](std::size_t begin, std::size_t end) {  // children [begin, end) in one page
    std::size_t used = 12;
    for (std::size_t i = begin; i + 1 < end; ++i) used += cell_size(level[i]);
    return used <= page_size_;
  };
  const auto write_node = [&](std::size_t begin, std::size_t end, std::uint32_t at) {
    std::fill(page.begin(), page.end(), std::byte{0});
    std::size_t content = page_size_;
    std::size_t cells = 0;
    for (std::size_t i = begin; i + 1 < end; ++i) {
      std::byte cell[4 + 9];
      put_be(cell, level[i].page, 4);
      const std::size_t size = 4 + put_varint(cell + 4, level[i].max_rowid);
      content -= size;
      std::memcpy(&page[content], cell, size);
      put_be(&page[12 + 2 * cells], content, 2);
      ++cells;
    }
    page[0] = kInteriorTable;
    put_be(&page[3], cells, 2);
    put_be(&page[5], content, 2);
    put_be(&page[8], level[end - 1].page, 4);
    write_all(fd, page.data(), page_size_, page_offset(at), path);
  };
  while (!fits(0, level.size())) {
    std::vector<Child> up;
    std::size_t begin = 0;
    while (begin < level.size()) {
      std::size_t end = begin + 1;
      for (std::size_t used = 12; end < level.size() && used + cell_size(level[end - 1]) <= page_size_; ++end) {
        used += cell_size(level[end - 1]);
      }
      if (level.size() - end == 1) --end;  // leave the last node two children
      write_node(begin, end, next_page);
      up.push_back({next_page++, level[end - 1].max_rowid});
      begin = end;
    }
    level.swap(up);
  }
  write_node(0, level.size(), root_);
}

void write_table_pages(const std::string& path, std::size_t page_size, PageSpill& spill,
                       std::span<TablePages* const> tables) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) fail_io("reopening", path);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  std::byte header[100];
  if (::pread(fd, header, sizeof header, 0) != static_cast<ssize_t>(sizeof header)) fail_io("reading the header of", path);
  struct stat st{};
  if (::fstat(fd, &st) != 0) fail_io("reading the size of", path);
  const auto pages = static_cast<std::uint32_t>(get_be(header + 28, 4));
  const std::uint64_t change = get_be(header + 24, 4);
  // The header's page count is the file's size when it was written with the change counter
  // (offset 92 = offset 24); the pages go after the last one.
  if (get_be(header + 16, 2) != page_size || header[20] != std::byte{0} || get_be(header + 92, 4) != change ||
      static_cast<std::uint64_t>(st.st_size) != static_cast<std::uint64_t>(pages) * page_size) {
    throw std::runtime_error("hdrive::log: '" + path + "' is not the file its writer closed");
  }
  spill.copy_to(fd, static_cast<std::uint64_t>(pages) * page_size);
  std::uint32_t next = pages + 1 + spill.pages();
  for (TablePages* t : tables) t->finish(fd, pages + 1, next, path);
  put_be(header + 28, next - 1, 4);
  put_be(header + 24, change + 1, 4);
  put_be(header + 92, change + 1, 4);
  write_all(fd, header, sizeof header, 0, path);
}

}  // namespace hdrive::log::detail
