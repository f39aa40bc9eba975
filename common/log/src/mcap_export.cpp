#include "hdrive/log/mcap_export.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "hdrive/log/mcap_writer.h"

namespace hdrive::log {

namespace {

void json_string(std::string& s, std::string_view text) {
  s += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      s += u;
    } else {
      s += c;
    }
  }
  s += '"';
}

void json_number(std::string& s, double v, bool integer) {
  if (!std::isfinite(v)) {
    s += "null";  // JSON has no NaN or infinity
    return;
  }
  char text[32];
  const auto r = integer ? std::to_chars(text, text + sizeof text, static_cast<long long>(v))
                         : std::to_chars(text, text + sizeof text, v);
  s.append(text, r.ptr);
}

std::string json_schema(const std::string& topic, const std::vector<ColumnSpec>& columns) {
  std::string s = "{\"type\":\"object\",\"title\":";
  json_string(s, topic);
  s += ",\"properties\":{";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const ColumnSpec& c = columns[i];
    if (i) s += ',';
    json_string(s, c.name);
    s += c.type == ColumnType::text ? ":{\"type\":\"string\"" : c.type == ColumnType::integer ? ":{\"type\":[\"integer\",\"null\"]" : ":{\"type\":[\"number\",\"null\"]";
    s += ",\"description\":";
    json_string(s, c.unit.empty() ? c.description : c.description + " [" + c.unit + "]");
    s += '}';
  }
  return s + "}}";
}

std::uint64_t nanoseconds(double t) { return std::isfinite(t) && t > 0.0 ? static_cast<std::uint64_t>(std::llround(t * 1e9)) : 0; }

}  // namespace

void export_mcap(const LogReader& reader, std::ostream& out) {
  McapWriter mcap(out, "hdrive log export");
  std::vector<std::pair<std::uint16_t, TableData>> tables;
  for (const std::string& name : reader.topics()) {
    const std::string topic = "hdrive/" + name;
    const std::vector<ColumnSpec> columns = reader.columns(name);
    const std::uint16_t schema = mcap.add_schema(topic, "jsonschema", json_schema(topic, columns));
    tables.emplace_back(mcap.add_channel(schema, topic, "json", {{"table", name}}), reader.read(name));
  }
  for (const auto& [channel, table] : tables) {
    const ColumnData& t = table.column("t");
    const ColumnData* seq = nullptr;
    for (const ColumnData& c : table.columns)
      if (c.spec.name == "seq") seq = &c;
    std::string row;
    for (std::size_t r = 0; r < table.rows(); ++r) {
      row.assign("{");
      for (std::size_t c = 0; c < table.columns.size(); ++c) {
        const ColumnData& col = table.columns[c];
        if (c) row += ',';
        json_string(row, col.spec.name);
        row += ':';
        if (col.spec.type == ColumnType::text) {
          json_string(row, col.text[r]);
        } else {
          json_number(row, col.values[r], col.spec.type == ColumnType::integer);
        }
      }
      row += '}';
      const auto sequence = seq != nullptr && std::isfinite(seq->values[r]) ? static_cast<std::uint32_t>(seq->values[r]) : static_cast<std::uint32_t>(r);
      mcap.add_message(channel, sequence, nanoseconds(t.values[r]), nanoseconds(t.values[r]), row);
    }
  }
  mcap.add_metadata("hdrive_run", reader.meta_entries());
  McapPairs events;
  for (const auto& [channel, table] : tables) {
    (void)channel;
    if (table.topic != "event") continue;
    const ColumnData& t = table.column("t");
    const ColumnData& message = table.column("message");
    for (std::size_t r = 0; r < table.rows(); ++r) {
      char key[48];
      std::snprintf(key, sizeof key, "%06zu t=%.6f", r, t.values[r]);
      events.emplace_back(key, message.text[r]);
    }
  }
  mcap.add_metadata("hdrive_events", events);
  mcap.finish();
}

}  // namespace hdrive::log
