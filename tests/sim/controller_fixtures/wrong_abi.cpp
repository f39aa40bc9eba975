// A controller plugin fixture built for another controller ABI version: the loader must refuse it.
#include <cstdint>

extern "C" __attribute__((visibility("default"))) std::uint32_t hdrive_controller_abi_version() { return 999; }
