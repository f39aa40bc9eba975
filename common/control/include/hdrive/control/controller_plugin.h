// The controller plugin ABI: a controller built as a shared library outside hdrive
// (libhdrive_controller_<name>.so) and loaded by name (hdrive/controller_loader/controller_loader.h,
// docs/controllers.md). A plugin exports three C functions; HDRIVE_CONTROLLER_PLUGIN(make) writes
// them for a factory `std::unique_ptr<hdrive::Controller> make(const hdrive::ControllerContext&,
// std::string_view config)` that may throw std::exception for a bad configuration.
//
// The interface crosses the library boundary as a C++ class, so plugin and hdrive must be built
// with the same compiler ABI and the same controller_interface.h: the loader refuses a plugin
// whose hdrive_controller_abi_version() is not kControllerAbiVersion. Bump it whenever
// controller_interface.h or this header changes a type or a virtual function, or a type they
// carry changes its layout (Rigid3Params, MachineGeometry, TrajectorySample, MachineCurrents).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <string_view>

#include "hdrive/control/controller_interface.h"

namespace hdrive {

/// The ABI version of controller_interface.h and this header. 2: Controller::get() (a virtual
/// function more: a version-1 plugin's vtable has no slot for it).
inline constexpr std::uint32_t kControllerAbiVersion = 2;

/// The exported symbols' names (the loader looks them up).
inline constexpr const char* kControllerAbiVersionSymbol = "hdrive_controller_abi_version";
inline constexpr const char* kControllerCreateSymbol = "hdrive_controller_create";
inline constexpr const char* kControllerDestroySymbol = "hdrive_controller_destroy";

}  // namespace hdrive

extern "C" {
/// The plugin's kControllerAbiVersion when it was built.
using hdrive_controller_abi_version_fn = std::uint32_t (*)();
/// A new controller for `context` configured by `config` (the YAML text of its configuration, or
/// null for none); null on failure with a message in error[0..error_size) (NUL-terminated).
using hdrive_controller_create_fn = hdrive::Controller* (*)(const hdrive::ControllerContext* context,
                                                            const char* config, char* error,
                                                            std::size_t error_size);
/// Destroys a controller hdrive_controller_create made (in the plugin, which allocated it).
using hdrive_controller_destroy_fn = void (*)(hdrive::Controller* controller);
}

/// Defines the three exported functions of a plugin around `make` (see the top of this file).
#define HDRIVE_CONTROLLER_PLUGIN(make)                                                                  \
  extern "C" __attribute__((visibility("default"))) std::uint32_t hdrive_controller_abi_version() {     \
    return ::hdrive::kControllerAbiVersion;                                                             \
  }                                                                                                     \
  extern "C" __attribute__((visibility("default"))) ::hdrive::Controller* hdrive_controller_create(     \
      const ::hdrive::ControllerContext* context, const char* config, char* error, std::size_t error_size) { \
    try {                                                                                               \
      return make(*context, config != nullptr ? std::string_view(config) : std::string_view()).release(); \
    } catch (const std::exception& e) {                                                                 \
      if (error != nullptr && error_size > 0) std::snprintf(error, error_size, "%s", e.what());         \
    } catch (...) {                                                                                     \
      if (error != nullptr && error_size > 0) std::snprintf(error, error_size, "unknown exception");    \
    }                                                                                                   \
    return nullptr;                                                                                     \
  }                                                                                                     \
  extern "C" __attribute__((visibility("default"))) void hdrive_controller_destroy(::hdrive::Controller* c) { \
    delete c;                                                                                           \
  }
