#pragma once
// The built-in gaits' registry entries (private to src/gaits/): each is
// defined in its gait's own file and added in registry.cpp.
#include "snakesim/gaits/gait.hpp"
#include "snakesim/gaits/pedal_wave.hpp"

namespace snakesim {

GaitEntry noGaitEntry();
GaitEntry serpenoidGaitEntry();
GaitEntry sinusoidGaitEntry();
GaitEntry torqueWaveGaitEntry();
GaitEntry pedalWaveGaitEntry();

}  // namespace snakesim
