// disk_full_probe DIR: writes DIR/run.db through an AsyncLogWriter until the filesystem under DIR
// is full, goes on pushing for as many rows again, stops, and prints on stdout what each table
// was handed and what became of it (JSON, checked by check_disk_full.py against the file).
// Exit 0 after a disk-full failure, 1 otherwise. Rows carry seq 0, 1, 2... per table; every 64
// rows the producer waits until the writer has taken them, so no row is dropped, every row pushed
// must end up committed or lost, and both tables are mid-run when the disk fills.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>

#include "hdrive/log/async_log_writer.h"

namespace {

using namespace hdrive::log;

constexpr std::uint64_t kRowsAfterFailure = 20000;
constexpr std::uint64_t kGiveUpRows = 50'000'000;  // far more than any small test filesystem holds

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: disk_full_probe DIR\n");
    return 2;
  }
  const std::string path = std::string(argv[1]) + "/run.db";
  AsyncOptions options;
  options.ring_rows = 1U << 14;
  options.writer.commit_rows = 256;  // many batches: the disk fills in the middle of the run
  AsyncLogWriter writer(path, options);
  const TableHandle telemetry = writer.add_table(
      {"servo_telemetry",
       {{"t", ColumnType::real, "s", ""}, {"seq", ColumnType::integer, "", ""}, {"e_x", ColumnType::real, "m", ""},
        {"i_x", ColumnType::real, "A", ""}}});
  const TableHandle event = writer.add_table({"event",
                                              {{"t", ColumnType::real, "s", ""},
                                               {"seq", ColumnType::integer, "", ""},
                                               {"message", ColumnType::text, "", ""}}});
  writer.start();

  std::uint64_t pushed[2] = {0, 0}, gaps = 0, after = 0, i = 0;
  for (; after < kRowsAfterFailure && i < kGiveUpRows; ++i) {
    const double t = static_cast<double>(i) * 2.5e-4;
    const double row[] = {t, static_cast<double>(i), 1e-6 * static_cast<double>(i), -0.5};
    if (writer.push(telemetry, row) == PushStatus::ok) ++pushed[0];
    if (i % 4 == 0) {
      const Value ev[] = {t, static_cast<std::int64_t>(i / 4), std::string_view("a sample event message")};
      if (writer.push(event, ev) == PushStatus::ok) ++pushed[1];
    }
    if (i % 1000 == 999 && writer.push_gap(telemetry, t, static_cast<std::int64_t>(i), static_cast<std::int64_t>(i)) ==
                               PushStatus::ok) {
      ++gaps;
    }
    if (i % 64 == 0) {
      while (writer.fullest_ring() > 0.0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (writer.failure() != StorageFailure::none) ++after;
  }
  writer.stop();

  const TableHandle handles[] = {telemetry, event};
  const char* names[] = {"servo_telemetry", "event"};
  std::printf("{\"failure\": \"%s\", \"loss_recorded\": %s, \"gaps_pushed\": %llu, \"tables\": {",
              std::string(storage_failure_name(writer.failure())).c_str(), writer.loss_recorded() ? "true" : "false",
              static_cast<unsigned long long>(gaps));
  for (int k = 0; k < 2; ++k) {
    std::printf("%s\"%s\": {\"pushed\": %llu, \"dropped\": %llu, \"committed\": %llu, \"lost\": %llu}", k ? ", " : "",
                names[k], static_cast<unsigned long long>(pushed[k]),
                static_cast<unsigned long long>(writer.dropped(handles[k])),
                static_cast<unsigned long long>(writer.committed(handles[k])),
                static_cast<unsigned long long>(writer.lost(handles[k])));
  }
  std::printf("}, \"loss\": %s}\n", writer.loss_json().c_str());
  std::fprintf(stderr, "disk_full_probe: %llu rows offered; failure: %s\n", static_cast<unsigned long long>(i),
               writer.failure_message().c_str());
  return writer.failure() == StorageFailure::disk_full ? 0 : 1;
}
