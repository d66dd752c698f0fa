// Counts heap allocations of this process while counting is on: the global operator new of the
// `recoat` binary (allocation_counter.cpp). `recoat bench` uses it to show that the real-time
// predictor's loop allocates nothing (the firmware rule, ARCHITECTURE.md).
#pragma once

namespace recoat::cli {

void start_counting_allocations();
// Stops counting and returns the allocations since start_counting_allocations().
long stop_counting_allocations();

}  // namespace recoat::cli
