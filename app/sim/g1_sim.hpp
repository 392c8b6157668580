#pragma once
// lapsurgie-sim --robot g1: the patient side as a Unitree G1 at the joint
// level (docs/g1.md "The simulated G1"), with the same trainer box,
// rendered endoscope and calibration camera as the task-space simulator.

#include "sim_options.hpp"
#include "sim_setup.hpp"

namespace lapsurgie::app {

/// Runs until SIGINT/SIGTERM or --run-for; returns the exit code.
int run_g1(const SimOptions& options, const SimInputs& inputs);

}  // namespace lapsurgie::app
