// Fuzz target: operator commands and parameter updates from raw bytes, as a subscriber receives
// them: Cyclone DDS's checks of a received CDR payload (dds_stream_normalize_data, which refuses
// what the type cannot hold), its read into the idlc struct, the service's from_wire into the
// signals message, then the consumer: SupervisorNode::handle for an OperatorCommand (one node
// per input, so a sequence of commands walks the state machine), the logger's row for a
// ParameterUpdate (its only in-tree consumer besides the emulated bridge's fault hook).
// Input: byte 0 selects (bit 0: big-endian, bit 1: XCDR2, bit 2: ParameterUpdate); then frames
// of one length byte and that many payload bytes (the serialized sample, no encapsulation header).
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstring>

#include "fuzz_support.h"
#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/service/wire.h"
#include "hdrive/log/log_rows.h"

namespace {

using hdrive::fuzz::finding;

/// Checks and reads one payload into `sample` (zeroed); false when Cyclone refuses it.
template <typename W>
bool decode(const dds_topic_descriptor_t& desc, const std::uint8_t* bytes, std::uint32_t size, bool bswap,
            std::uint32_t xcdr, W& sample) {
  // Aligned, writable copy: normalize byte-swaps in place and the stream reads words.
  std::vector<std::uint64_t> buffer(size / 8 + 1);
  std::memcpy(buffer.data(), bytes, size);
  char* data = reinterpret_cast<char*>(buffer.data());
  std::uint32_t off = 0;
  if (dds_stream_normalize_data(data, &off, size, bswap, xcdr, desc.m_ops) == nullptr) return false;
  // Cyclone 0.10.2 accepts some payloads a few bytes short of their last member and reports
  // off > size (docs/fuzzing.md, "Findings"). Not ours to fix: such a payload counts as refused
  // here (the zero-padded buffer above keeps normalize's read inside it).
  if (off > size) return false;
  std::memset(static_cast<void*>(&sample), 0, sizeof sample);
  dds_istream_t is;
  dds_istream_init(&is, size, data, xcdr);
  (void)dds_stream_read(&is, reinterpret_cast<char*>(&sample), desc.m_ops);
  dds_istream_fini(&is);
  return true;
}

template <std::size_t N>
void check_text(const hdrive::signals::Text<N>& t, const char* what) {
  if (t.view().size() > N) finding(std::string(what) + " longer than its bound");
}

void operator_command(hdrive::nodes::SupervisorNode& node, const hdrive_msg_OperatorCommand& w) {
  hdrive::signals::OperatorCommand c;
  hdrive::service::from_wire(w, c);
  check_text(c.argument, "argument");
  const hdrive::signals::CommandAck ack = node.handle(c);
  if (ack.command_id != c.command_id || ack.client_id != c.client_id) finding("ack does not echo the command");
  if (ack.state != node.state()) finding("ack state is not the node's state");
  check_text(ack.reason, "ack reason");
  if (ack.reason.view().empty()) finding("ack without a reason");
  hdrive_msg_CommandAck wire_ack{};
  hdrive::service::to_wire(ack, wire_ack);
  if (std::strlen(wire_ack.reason) >= sizeof wire_ack.reason) finding("ack reason not terminated on the wire");
}

void parameter_update(const hdrive_msg_ParameterUpdate& w) {
  hdrive::signals::ParameterUpdate u;
  hdrive::service::from_wire(w, u);
  check_text(u.target, "target");
  check_text(u.name, "name");
  if (u.target.view() != std::string_view(w.target) || u.name.view() != std::string_view(w.name)) {
    finding("from_wire changed a text field");
  }
  hdrive::log::Row row;
  const auto cells = hdrive::log::to_row(u, row, 1.0);
  if (cells.size() != hdrive::log::table_spec<hdrive::signals::ParameterUpdate>().columns.size()) {
    finding("log row width differs from the table");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool bswap = (data[0] & 1) != 0;
  const std::uint32_t xcdr = (data[0] & 2) != 0 ? CDR_ENC_VERSION_2 : CDR_ENC_VERSION_1;
  const bool update = (data[0] & 4) != 0;
  hdrive::nodes::SupervisorNode node{hdrive::nodes::SupervisorNodeConfig{}};
  std::size_t at = 1;
  while (at < size) {
    const std::size_t n = std::min<std::size_t>(data[at], size - at - 1);
    const std::uint8_t* payload = data + at + 1;
    at += 1 + n;
    const auto len = static_cast<std::uint32_t>(n);
    if (update) {
      hdrive_msg_ParameterUpdate w;
      if (decode(hdrive_msg_ParameterUpdate_desc, payload, len, bswap, xcdr, w)) parameter_update(w);
    } else {
      hdrive_msg_OperatorCommand w;
      if (decode(hdrive_msg_OperatorCommand_desc, payload, len, bswap, xcdr, w)) operator_command(node, w);
    }
  }
  return 0;
}
