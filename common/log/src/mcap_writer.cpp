#include "hdrive/log/mcap_writer.h"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>

namespace hdrive::log {

namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
enum Op : std::uint8_t {
  header = 0x01, footer = 0x02, schema = 0x03, channel = 0x04, message = 0x05, chunk = 0x06,
  message_index = 0x07, chunk_index = 0x08, statistics = 0x0b, metadata = 0x0c, metadata_index = 0x0d,
  summary_offset = 0x0e, data_end = 0x0f,
};

// Little-endian fields, MCAP's only byte order.
template <typename T>
void put(std::string& s, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) s.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
}
void put_str(std::string& s, std::string_view v) {
  put<std::uint32_t>(s, static_cast<std::uint32_t>(v.size()));
  s.append(v);
}
void put_pairs(std::string& s, const McapPairs& pairs) {
  std::string body;
  for (const auto& [k, v] : pairs) {
    put_str(body, k);
    put_str(body, v);
  }
  put_str(s, body);
}
std::string record(std::uint8_t op, std::string_view content) {
  std::string r(1, static_cast<char>(op));
  put<std::uint64_t>(r, content.size());
  r.append(content);
  return r;
}
unsigned long crc(unsigned long seed, std::string_view bytes) {
  return crc32(seed, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()));
}

}  // namespace

McapWriter::McapWriter(std::ostream& out, std::string_view library, std::size_t chunk_bytes)
    : out_(out), chunk_bytes_(std::max<std::size_t>(chunk_bytes, 1)) {
  write(kMagic);
  data_crc_ = crc(0, kMagic);  // the data section's CRC runs from the file's first byte
  std::string h;
  put_str(h, "");
  put_str(h, library);
  write_record(Op::header, h);
}

void McapWriter::write(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw std::runtime_error("MCAP: write failed after " + std::to_string(offset_) + " bytes");
  offset_ += bytes.size();
}

void McapWriter::write_record(std::uint8_t op, std::string_view content) {
  const std::string r = record(op, content);
  if (!finished_) data_crc_ = crc(data_crc_, r);
  write(r);
}

void McapWriter::check_open() const {
  if (finished_) throw std::logic_error("MCAP: the file is finished");
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  check_open();
  std::string s;
  put<std::uint16_t>(s, ++schema_count_);
  put_str(s, name);
  put_str(s, encoding);
  put_str(s, data);
  write_record(Op::schema, s);
  schemas_ += record(Op::schema, s);
  return schema_count_;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                      const McapPairs& meta) {
  check_open();
  std::string c;
  put<std::uint16_t>(c, ++channel_count_);
  put<std::uint16_t>(c, schema_id);
  put_str(c, topic);
  put_str(c, message_encoding);
  put_pairs(c, meta);
  write_record(Op::channel, c);
  channels_ += record(Op::channel, c);
  return channel_count_;
}

void McapWriter::add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                             std::uint64_t publish_time, std::string_view data) {
  check_open();
  std::string m;
  put<std::uint16_t>(m, channel_id);
  put<std::uint32_t>(m, sequence);
  put<std::uint64_t>(m, log_time);
  put<std::uint64_t>(m, publish_time);
  m.append(data);
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_ += record(Op::message, m);
  if (messages_ == 0) first_time_ = last_time_ = log_time;
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++messages_;
  ++per_channel_[channel_id];
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.start = chunk_start_;
  ci.end = chunk_end_;
  ci.offset = offset_;
  ci.size = chunk_.size();
  std::string c;
  put<std::uint64_t>(c, chunk_start_);
  put<std::uint64_t>(c, chunk_end_);
  put<std::uint64_t>(c, chunk_.size());  // uncompressed size
  put<std::uint32_t>(c, static_cast<std::uint32_t>(crc(0, chunk_)));
  put_str(c, "");  // no compression
  put<std::uint64_t>(c, chunk_.size());
  c += chunk_;
  write_record(Op::chunk, c);
  ci.length = offset_ - ci.offset;
  const std::uint64_t indexes_start = offset_;
  for (const auto& [id, entries] : chunk_index_) {
    std::string mi;
    put<std::uint16_t>(mi, id);
    put<std::uint32_t>(mi, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      put<std::uint64_t>(mi, t);
      put<std::uint64_t>(mi, off);
    }
    ci.index_offsets[id] = offset_;
    write_record(Op::message_index, mi);
  }
  ci.index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::add_metadata(std::string_view name, const McapPairs& entries) {
  check_open();
  flush_chunk();  // metadata records stand outside chunks
  std::string m;
  put_str(m, name);
  put_pairs(m, entries);
  const std::uint64_t at = offset_;
  write_record(Op::metadata, m);
  std::string idx;
  put<std::uint64_t>(idx, at);
  put<std::uint64_t>(idx, offset_ - at);
  put_str(idx, name);
  metadata_indexes_ += record(Op::metadata_index, idx);
  ++metadata_count_;
}

void McapWriter::finish() {
  check_open();
  flush_chunk();
  std::string de;
  put<std::uint32_t>(de, static_cast<std::uint32_t>(data_crc_));
  write_record(Op::data_end, de);
  finished_ = true;

  // Summary, grouped by opcode; each group located by a Summary Offset record.
  std::string chunk_indexes;
  for (const ChunkIndex& ci : chunks_) {
    std::string r;
    put<std::uint64_t>(r, ci.start);
    put<std::uint64_t>(r, ci.end);
    put<std::uint64_t>(r, ci.offset);
    put<std::uint64_t>(r, ci.length);
    std::string offsets;
    for (const auto& [id, at] : ci.index_offsets) {
      put<std::uint16_t>(offsets, id);
      put<std::uint64_t>(offsets, at);
    }
    put_str(r, offsets);
    put<std::uint64_t>(r, ci.index_length);
    put_str(r, "");
    put<std::uint64_t>(r, ci.size);  // compressed size = uncompressed size
    put<std::uint64_t>(r, ci.size);
    chunk_indexes += record(Op::chunk_index, r);
  }
  std::string stats;
  put<std::uint64_t>(stats, messages_);
  put<std::uint16_t>(stats, schema_count_);
  put<std::uint32_t>(stats, channel_count_);
  put<std::uint32_t>(stats, 0);  // attachments
  put<std::uint32_t>(stats, metadata_count_);
  put<std::uint32_t>(stats, static_cast<std::uint32_t>(chunks_.size()));
  put<std::uint64_t>(stats, first_time_);
  put<std::uint64_t>(stats, last_time_);
  std::string counts;
  for (const auto& [id, n] : per_channel_) {
    put<std::uint16_t>(counts, id);
    put<std::uint64_t>(counts, n);
  }
  put_str(stats, counts);

  const std::uint64_t summary_start = offset_;
  unsigned long summary_crc = 0;
  std::string offsets;
  const std::pair<std::uint8_t, std::string> groups[] = {{Op::schema, schemas_},
                                                         {Op::channel, channels_},
                                                         {Op::chunk_index, chunk_indexes},
                                                         {Op::metadata_index, metadata_indexes_},
                                                         {Op::statistics, record(Op::statistics, stats)}};
  for (const auto& [op, bytes] : groups) {
    if (bytes.empty()) continue;
    std::string so;
    put<std::uint8_t>(so, op);
    put<std::uint64_t>(so, offset_);
    put<std::uint64_t>(so, bytes.size());
    offsets += record(Op::summary_offset, so);
    summary_crc = crc(summary_crc, bytes);
    write(bytes);
  }
  const std::uint64_t summary_offset_start = offset_;
  summary_crc = crc(summary_crc, offsets);
  write(offsets);
  // The footer's CRC covers the summary through the footer's own offset fields.
  std::string f(1, static_cast<char>(Op::footer));
  put<std::uint64_t>(f, 20);
  put<std::uint64_t>(f, summary_start);
  put<std::uint64_t>(f, summary_offset_start);
  summary_crc = crc(summary_crc, f);
  put<std::uint32_t>(f, static_cast<std::uint32_t>(summary_crc));
  write(f);
  write(kMagic);
  out_.flush();
}

}  // namespace hdrive::log
