#pragma once
// A deliberate upward include (model -> sim): check_layers must reject it.
#include "snakesim/sim/simulate.hpp"
