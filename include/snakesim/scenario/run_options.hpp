#pragma once
/// The run length and outputs of a scenario (its `run` and `output` keys),
/// as simulate() takes them.
#include <optional>

#include "snakesim/spatial/spatial.hpp"

namespace snakesim {

struct RunOptions {
  double duration = 10.0;            ///< s
  double output_rate = 100.0;        ///< rows per second of simulated time (Hz); 0 = every step
  std::optional<Vec2> forward;       ///< forward direction; empty = initial tail-to-head
};

}  // namespace snakesim
