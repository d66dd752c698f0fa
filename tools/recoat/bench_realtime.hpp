// The real-time benchmark of `recoat bench` (docs/cli.md, key `realtime`): per-layer latency of
// the window DEM over a job of many layers, the real-time margin (recoating time / compute time)
// at full and bench scale, and the heap allocations in the prediction loop.
#pragma once

#include <nlohmann/json.hpp>

namespace recoat::cli {

// `layers` predictions of a varied job; prints progress lines unless quiet.
nlohmann::json realtime_bench(int layers, bool quiet);

}  // namespace recoat::cli
