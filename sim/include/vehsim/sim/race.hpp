// Everything needed to race: the step-by-step simulation, racers and their registry, the
// built-in racers.
#pragma once

#include "vehsim/sim/builtin_racers.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/sim/simulation.hpp"
