// Fuzz target: plant parameter YAML (common/params, sim/params/*.yaml). Input: the YAML text.
// ParamsError is the documented error; a set that parses must survive to_yaml and parse back
// to the same values (to_yaml writes the shortest text that reads back exactly).
#include <cstring>
#include <type_traits>

#include "fuzz_support.h"
#include "hdrive/params/plant_params.h"

namespace {

// Both parameter structs hold only doubles: comparing bytes is comparing values exactly.
template <typename P>
void check_round_trip(const P& p) {
  const hdrive::PlantParams back = hdrive::parse_plant_params(hdrive::to_yaml(p), "round trip");
  const P* q = nullptr;
  if constexpr (std::is_same_v<P, hdrive::Rigid3Params>) {
    if (back.model == hdrive::ModelKind::rigid3) q = &back.rigid3;
  } else {
    if (back.model == hdrive::ModelKind::tilt4) q = &back.tilt4;
  }
  if (q == nullptr) hdrive::fuzz::finding("to_yaml round trip changed the model");
  if (std::memcmp(&p, q, sizeof p) != 0) hdrive::fuzz::finding("to_yaml round trip changed a value");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hdrive::PlantParams p;
  try {
    p = hdrive::parse_plant_params(text, "fuzz.yaml");
  } catch (const hdrive::ParamsError&) {
    return 0;
  }
  if (p.model == hdrive::ModelKind::rigid3) {
    check_round_trip(p.rigid3);
  } else {
    check_round_trip(p.tilt4);
  }
  return 0;
}
