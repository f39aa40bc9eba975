#pragma once
// Where hdrive's data files are at run time: deployment examples (deploy/), plant parameters
// (sim/params/), the dashboard's page (dashboard/), the plot script (scripts/) and the IDL (idl/).
// The install layout puts them under <prefix>/share/hdrive beside <prefix>/bin; the build tree
// mirrors it (build/share/hdrive links to the sources), so no binary needs the source tree's path.

#include <optional>
#include <string>
#include <string_view>

namespace hdrive::runtime {

/// The folder of the running executable (/proc/self/exe), "." if unknown.
[[nodiscard]] std::string executable_dir();

/// The data folder: `env_value` (HDRIVE_DATA_DIR) when set and non-empty, else
/// `exe_dir`/../share/hdrive; nullopt when that folder does not exist.
[[nodiscard]] std::optional<std::string> find_data_dir(const char* env_value, const std::string& exe_dir);

/// find_data_dir for this process. Throws std::runtime_error naming the folder looked at and
/// HDRIVE_DATA_DIR when there is none.
[[nodiscard]] std::string data_dir();

/// data_dir() + "/" + relative (e.g. "deploy/roudi.toml"); the file need not exist.
[[nodiscard]] std::string data_path(std::string_view relative);

}  // namespace hdrive::runtime
