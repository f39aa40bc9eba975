// Shared set-ups of the twin tests: a rigid3 plant whose link barely couples to the carriages
// (m_3 tiny), so an axis behaves as the single mass the effect's formula assumes, no end stops.
#pragma once

#include "hdrive/twin/twin_plant.h"

namespace hdrive::twin::testing {

/// Table 4.1 with the link's coupling removed (m_3 l = 1e-9 of the nominal) and no bearing friction.
inline Rigid3Params decoupled_rigid3() {
  Rigid3Params p;
  p.m_3 = 4e-11;
  p.friction = {};
  return p;
}

inline Rigid3Twin make_twin(const Rigid3Params& p, const TwinEffects& e, double period, int substeps = 1) {
  return Rigid3Twin(p, e, period, MachineGeometry{}, substeps, MachineTravel::unbounded());
}

}  // namespace hdrive::twin::testing
