// The controller loader: finds the controller plugin NAME (controller_plugin.h) as the file
// libhdrive_controller_NAME.so in, in this order,
//   1. each directory of HDRIVE_CONTROLLER_PATH (a colon-separated list, like PATH), then
//   2. <directory of the running executable>/../lib/hdrive/controllers (an installed hdrive's,
//      and a build tree's bin/../lib/hdrive/controllers),
// loads the first one found, checks its ABI version and creates its controller. Every failure is
// a ControllerLoadError whose message names the file and what to do (docs/controllers.md).
// Called when a node is built, off the loop: it allocates, reads files and throws.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hdrive/control/controller_interface.h"

namespace hdrive {

/// A configuration error (as the nodes' std::invalid_argument): the plugin is missing or unusable.
class ControllerLoadError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A plugin's controller and the library it came from: the controller is destroyed by the
/// plugin before the library is closed.
class LoadedController {
 public:
  LoadedController(const LoadedController&) = delete;
  LoadedController& operator=(const LoadedController&) = delete;
  ~LoadedController();

  [[nodiscard]] Controller& controller() { return *controller_; }
  [[nodiscard]] const Controller& controller() const { return *controller_; }
  /// The file it was loaded from.
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  friend std::unique_ptr<LoadedController> load_controller(std::string_view, const ControllerContext&,
                                                           const std::string&);
  LoadedController() = default;
  void* library_ = nullptr;
  Controller* controller_ = nullptr;
  void (*destroy_)(Controller*) = nullptr;
  std::string path_;
};

/// "libhdrive_controller_NAME.so".
[[nodiscard]] std::string controller_library_name(std::string_view name);
/// The directories searched, in order (HDRIVE_CONTROLLER_PATH's, then the executable's).
[[nodiscard]] std::vector<std::string> controller_search_path();
/// Loads the plugin `name` (letters, digits, '_' and '-') and creates its controller for
/// `context` with `config` (YAML text; empty: none). Throws ControllerLoadError.
[[nodiscard]] std::unique_ptr<LoadedController> load_controller(std::string_view name, const ControllerContext& context,
                                                                const std::string& config = "");

}  // namespace hdrive
