#include "hdrive/controller_loader/controller_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "hdrive/control/controller_plugin.h"
#include "hdrive/runtime/data_dir.h"

namespace hdrive {
namespace {

namespace fs = std::filesystem;

bool valid_name(std::string_view name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string listed(const std::vector<std::string>& dirs) {
  std::string s;
  for (const auto& d : dirs) s += "\n  " + d;
  return s;
}

/// A symbol of `library` (path `path`), or a ControllerLoadError naming both.
void* symbol(void* library, const std::string& path, const char* name) {
  dlerror();
  void* p = dlsym(library, name);
  if (p == nullptr) {
    dlclose(library);
    throw ControllerLoadError("controller plugin " + path + " does not export " + name +
                              ": not a controller plugin, or built without HDRIVE_CONTROLLER_PLUGIN(...) "
                              "(hdrive/control/controller_plugin.h, docs/controllers.md)");
  }
  return p;
}

}  // namespace

LoadedController::~LoadedController() {
  if (controller_ != nullptr && destroy_ != nullptr) destroy_(controller_);
  if (library_ != nullptr) dlclose(library_);
}

std::string controller_library_name(std::string_view name) {
  return "libhdrive_controller_" + std::string(name) + ".so";
}

std::vector<std::string> controller_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("HDRIVE_CONTROLLER_PATH"); env != nullptr) {
    const std::string_view list(env);
    std::size_t begin = 0;
    while (begin <= list.size()) {
      const std::size_t end = std::min(list.find(':', begin), list.size());
      if (end > begin) dirs.emplace_back(list.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  dirs.push_back((fs::path(runtime::executable_dir()) / ".." / "lib" / "hdrive" / "controllers").lexically_normal().string());
  return dirs;
}

std::unique_ptr<LoadedController> load_controller(std::string_view name, const ControllerContext& context,
                                                  const std::string& config) {
  if (!valid_name(name)) {
    throw ControllerLoadError("controller plugin name '" + std::string(name) +
                              "' is not a name: use letters, digits, '_' and '-' (plugin:NAME loads "
                              "libhdrive_controller_NAME.so)");
  }
  const std::string file = controller_library_name(name);
  const std::vector<std::string> dirs = controller_search_path();
  std::string path;
  for (const auto& d : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(d) / file, ec)) {
      path = (fs::path(d) / file).string();
      break;
    }
  }
  if (path.empty()) {
    throw ControllerLoadError("controller plugin '" + std::string(name) + "': " + file + " not found in" +
                              (dirs.empty() ? std::string(" any directory") : listed(dirs)) +
                              "\nput it in one of them or add its directory to HDRIVE_CONTROLLER_PATH "
                              "(docs/controllers.md)");
  }
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = dlerror();
    throw ControllerLoadError("controller plugin " + path + " cannot be loaded: " + (why ? why : "unknown error") +
                              "\nrebuild it against this hdrive (docs/controllers.md)");
  }
  const auto abi = reinterpret_cast<hdrive_controller_abi_version_fn>(symbol(library, path, kControllerAbiVersionSymbol));
  if (const std::uint32_t v = abi(); v != kControllerAbiVersion) {
    dlclose(library);
    throw ControllerLoadError("controller plugin " + path + " has controller ABI version " + std::to_string(v) +
                              ", this hdrive needs " + std::to_string(kControllerAbiVersion) +
                              ": rebuild the plugin against this hdrive's headers (docs/controllers.md)");
  }
  const auto create = reinterpret_cast<hdrive_controller_create_fn>(symbol(library, path, kControllerCreateSymbol));
  const auto destroy = reinterpret_cast<hdrive_controller_destroy_fn>(symbol(library, path, kControllerDestroySymbol));
  std::array<char, 512> error{};
  Controller* c = create(&context, config.empty() ? nullptr : config.c_str(), error.data(), error.size());
  if (c == nullptr) {
    dlclose(library);
    throw ControllerLoadError("controller plugin " + path + " refused its configuration: " +
                              (error[0] != '\0' ? std::string(error.data()) : std::string("no reason given")));
  }
  std::unique_ptr<LoadedController> loaded(new LoadedController());
  loaded->library_ = library;
  loaded->controller_ = c;
  loaded->destroy_ = destroy;
  loaded->path_ = path;
  return loaded;
}

}  // namespace hdrive
