// The data folder of an installed or built hdrive (data_dir.h).

#include "hdrive/runtime/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace hdrive::runtime {

namespace fs = std::filesystem;

std::string executable_dir() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "." : p.parent_path().string();
}

std::optional<std::string> find_data_dir(const char* env_value, const std::string& exe_dir) {
  std::error_code ec;
  const fs::path dir = env_value != nullptr && *env_value != '\0' ? fs::path(env_value)
                                                                  : fs::path(exe_dir) / ".." / "share" / "hdrive";
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  return fs::weakly_canonical(dir, ec).string();
}

std::string data_dir() {
  const char* env = std::getenv("HDRIVE_DATA_DIR");
  if (auto d = find_data_dir(env, executable_dir())) return *d;
  const std::string looked = env != nullptr && *env != '\0' ? std::string(env) + " (HDRIVE_DATA_DIR)"
                                                            : executable_dir() + "/../share/hdrive";
  throw std::runtime_error("hdrive's data folder (deploy/, sim/params/, dashboard/) is missing: looked at " + looked +
                           "; reinstall hdrive, or set HDRIVE_DATA_DIR to the folder that holds them");
}

std::string data_path(std::string_view relative) { return data_dir() + "/" + std::string(relative); }

}  // namespace hdrive::runtime
