// Helpers shared by the fuzz targets (tests/fuzz, docs/fuzzing.md).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace hdrive::fuzz {

/// A finding that is not a crash by itself (a broken invariant): print it and abort, which
/// libFuzzer records as a crash and the replay runner as a failure.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// A per-process scratch file under /dev/shm (parsers that take a path). The name is fixed per
/// process and target, so a run reuses one file instead of filling the tmpfs.
inline std::string write_scratch(const char* target, const char* suffix, const std::uint8_t* data, std::size_t size) {
  const std::string path = "/dev/shm/hdrive-fuzz-" + std::string(target) + "-" + std::to_string(getpid()) + suffix;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) finding("cannot write scratch file " + path);
  return path;
}

/// The input split at '\n' (an argv line per line, or KEY=VALUE lines).
inline std::vector<std::string> lines(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace hdrive::fuzz
