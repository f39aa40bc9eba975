#include "hdrive/control/virtual_model.h"

namespace hdrive {

void VirtualModel::seed(const Vec2& position, const Vec2& velocity) {
  position_ = position;
  velocity_ = velocity;
  acceleration_.setZero();
}

void VirtualModel::advance(const Vec2& acceleration, double dt) {
  position_ += velocity_ * dt + 0.5 * acceleration * dt * dt;
  velocity_ += acceleration * dt;
  acceleration_ = acceleration;
}

}  // namespace hdrive
