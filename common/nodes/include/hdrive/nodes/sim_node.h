// The simulator's per-sample logic (hdrive-sim and `hdrive simulate`): it plays the rig.
// It owns the sample clock (t = seq * period), publishes the measured state, holds the most
// recent current command (zero-order hold), and its own watchdog zeroes the currents when
// commands stop for `watchdog_periods` samples. A command with a non-finite current or an
// out-of-range one is not applied: currents go to zero, as a real amplifier's enable would.
// The plant's mechanical end stops (plant.h) hold the machine inside its travel whatever it is
// commanded; while the last step pressed an axis on a stop, the measured state carries the
// limit_switch flag, as the bridge reports its soft and skew limits.
// No middleware here: the service wraps it with DDS, the in-process simulator calls it directly.
#pragma once

#include <cstdint>
#include <memory>

#include "hdrive/model/plant.h"
#include "hdrive/signals/messages.h"

namespace hdrive::nodes {

struct SimNodeConfig {
  double period = 5e-4;            ///< sample period T [s]
  int watchdog_periods = 10;       ///< commands missing this many samples: currents zeroed
  double current_limit = 5.0;      ///< amplifier limit [A]; a command beyond it is refused
  signals::PlantSource source = signals::PlantSource::sim;
};

/// Why the last command was not applied (0 when it was).
enum class CommandRejection : std::uint32_t { none = 0, non_finite = 1, over_limit = 2, stale = 3 };

class SimNode {
 public:
  /// Throws std::invalid_argument for a null plant or an invalid configuration.
  SimNode(std::unique_ptr<Plant> plant, const SimNodeConfig& config);

  /// Restart at sample 0 from a link state, currents zero.
  void reset(const LinkState& initial);

  /// The measured state of the current sample (limit_switch while a plant end stop is touched).
  [[nodiscard]] signals::MeasuredState measure() const;
  /// The true state of the current sample, with the currents that will be held after it.
  [[nodiscard]] signals::PlantTruth truth() const;

  /// Takes a command for the current sample. Returns why it was refused (currents then zero).
  CommandRejection apply(const signals::CurrentCommand& command);
  /// Advances the plant one period with the held currents; returns false if the model failed
  /// (the state is then unchanged and the currents are zeroed).
  bool advance();

  [[nodiscard]] std::uint64_t seq() const { return seq_; }
  [[nodiscard]] double time() const { return static_cast<double>(seq_) * config_.period; }
  [[nodiscard]] const MachineCurrents& held_currents() const { return held_; }
  [[nodiscard]] bool watchdog_tripped() const { return watchdog_; }
  [[nodiscard]] const SimNodeConfig& config() const { return config_; }
  [[nodiscard]] const Plant& plant() const { return *plant_; }

 private:
  std::unique_ptr<Plant> plant_;
  SimNodeConfig config_;
  std::uint64_t seq_ = 0;
  std::uint64_t last_command_seq_ = 0;
  bool has_command_ = false;
  bool enabled_ = false;
  bool watchdog_ = false;
  MachineCurrents held_{};
};

}  // namespace hdrive::nodes
