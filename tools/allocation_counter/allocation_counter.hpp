// Counts heap allocations of this process while counting is on: a replacement global operator
// new (allocation_counter.cpp), linked into the `recoat` binary (`recoat bench`'s realtime
// `heap_allocations_in_loop`) and into the firmware tests (tests/firmware_model/
// allocation_test.cpp), to show that the real-time predictor allocates nothing (the firmware
// rule, ARCHITECTURE.md). Linking it replaces operator new for the whole program.
#pragma once

namespace recoat::tools {

void start_counting_allocations();
// Stops counting and returns the allocations since start_counting_allocations().
long stop_counting_allocations();

}  // namespace recoat::tools
