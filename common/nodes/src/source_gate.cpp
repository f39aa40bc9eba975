#include "hdrive/nodes/source_gate.h"

#include <cmath>
#include <stdexcept>

#include "hdrive/signals/valid_enums.h"

namespace hdrive::nodes {

SourceGate::SourceGate(signals::PlantSource self, double timeout) : self_(self), timeout_(timeout) {
  if (!(timeout > 0.0) || !std::isfinite(timeout)) throw std::invalid_argument("SourceGate: timeout must be > 0 s");
  if (self == signals::PlantSource::none) throw std::invalid_argument("SourceGate: a source must be sim or hardware");
}

void SourceGate::on_selection(const signals::PlantSelection& selection, double now) noexcept {
  if (!signals::valid_enums(selection)) {
    ++refused_;
    return;
  }
  last_ = selection;
  received_ = now;
}

bool SourceGate::active(double now) const noexcept {
  return last_ && last_->source == self_ && now - received_ <= timeout_;
}

}  // namespace hdrive::nodes
