// McapWriter: an MCAP file (https://mcap.dev/spec, major version 0) for Foxglove, Lichtblick and
// PlotJuggler. Chunked (uncompressed) and indexed: messages go into chunks of about chunk_bytes,
// each followed by its message indexes; the summary holds copies of the schemas and channels, a
// chunk index per chunk, a metadata index per metadata record and the statistics, grouped by
// opcode and located by summary offsets. CRC-32 (zlib's) on every chunk, the data section and
// the summary. Writes to any ostream and counts the bytes itself (offsets need no seeking).
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hdrive::log {

using McapPairs = std::vector<std::pair<std::string, std::string>>;

class McapWriter {
 public:
  /// Writes the magic and the Header record (profile "", `library`).
  McapWriter(std::ostream& out, std::string_view library, std::size_t chunk_bytes = 1u << 20);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A Schema record; ids count from 1 (0 means "no schema" in MCAP).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A Channel record on `schema` (0: none).
  std::uint16_t add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                            const McapPairs& metadata = {});
  /// One message [ns]; times in any order (the chunk's range and the index follow them).
  void add_message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
                   std::string_view data);
  /// A Metadata record (outside chunks) and its index in the summary.
  void add_metadata(std::string_view name, const McapPairs& entries);
  /// The last chunk, Data End, the summary, the summary offsets, the Footer and the magic.
  /// Nothing may be added afterwards (std::logic_error).
  void finish();

 private:
  struct ChunkIndex {
    std::uint64_t start = 0, end = 0, offset = 0, length = 0, index_length = 0, size = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void write(std::string_view bytes);
  void write_record(std::uint8_t op, std::string_view content);
  void flush_chunk();
  void check_open() const;

  std::ostream& out_;
  std::size_t chunk_bytes_;
  std::uint64_t offset_ = 0;       // bytes written so far
  unsigned long data_crc_ = 0;     // over the data section, from the magic on
  bool finished_ = false;
  std::string schemas_, channels_;  // their records again, for the summary
  std::uint16_t schema_count_ = 0, channel_count_ = 0;
  // The open chunk: its records, time range and per-channel (log time, offset) index.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  std::string metadata_indexes_;
  std::uint32_t metadata_count_ = 0;
  std::uint64_t messages_ = 0, first_time_ = 0, last_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> per_channel_;
};

}  // namespace hdrive::log
