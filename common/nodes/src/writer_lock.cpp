#include "hdrive/nodes/writer_lock.h"

#include <cmath>
#include <stdexcept>

namespace hdrive::nodes {

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

WriterLock::WriterLock(const WriterLockConfig& config) : config_(config) {
  if (!positive(config.lapse)) throw std::invalid_argument("writer lock: lapse must be > 0 s");
  if (!positive(config.foreign_trip)) throw std::invalid_argument("writer lock: foreign_trip must be > 0 s");
  if (!positive(config.foreign_gap)) throw std::invalid_argument("writer lock: foreign_gap must be > 0 s");
}

bool WriterLock::foreign(const SenderId& from, double now) noexcept {
  // A silent writer (killed, restarted, swapped out) frees the lock; the reader's own timeout
  // has made its outputs safe by then.
  if (locked_ && now - last_obeyed_ > config_.lapse) locked_ = false;
  if (!locked_ || from == obeyed_) return false;
  if (!run_ || now - run_last_ >= config_.foreign_gap) {
    run_ = true;
    run_since_ = now;
  }
  run_last_ = now;
  if (now - run_since_ >= config_.foreign_trip) tripped_ = true;
  return true;
}

bool WriterLock::obey(const SenderId& from, double now) noexcept {
  bool changed = false;
  if (!locked_) {
    locked_ = true;
    changed = writers_ == 0 || !(from == obeyed_);
    if (changed) ++writers_;
    obeyed_ = from;
  }
  last_obeyed_ = now;
  return changed;
}

void WriterLock::reset() noexcept {
  tripped_ = false;
  locked_ = false;
  run_ = false;
}

}  // namespace hdrive::nodes
