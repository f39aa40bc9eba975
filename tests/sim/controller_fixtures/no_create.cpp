// A controller plugin fixture with the right ABI version but no hdrive_controller_create: the
// loader must refuse it and name the missing symbol.
#include "hdrive/control/controller_plugin.h"

extern "C" __attribute__((visibility("default"))) std::uint32_t hdrive_controller_abi_version() {
  return hdrive::kControllerAbiVersion;
}
