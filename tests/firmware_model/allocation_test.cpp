// The firmware rule "the step loop allocates nothing" (ARCHITECTURE.md), shown with a counting
// allocator: the global operator new of this test executable counts calls while a flag is set.
// The predictor is built first (construction reserves everything), then predictions over
// several layers, commands and substrates run with counting on; the count must stay zero.
#include "firmware_model/realtime_predictor.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace recoat::firmware;

TEST_CASE("Predictions allocate nothing on the heap", "[firmware][allocation]") {
  WindowSettings s;
  s.measure_mm = 1.0;  // the default prefeed and warm-up (the pile must reach the gap), 2 bins
  Calibration cal;
  cal.valid = true;  // a fitted tier too, so the short-deadline path runs
  cal.fitted_coefficients = {0.7, 0.01, 0.0, 0.0, 0.0, 0.0};
  RealtimePredictor predictor(s, cal);
  LayerCommands c;
  c.segment_count = 2;
  c.segments[0] = {90.0, 160.0, 100.0, 0.05};
  c.segments[1] = {90.0, 200.0, 0.0, 0.0};

  // The counter itself works: a heap allocation while counting is seen.
  g_counting = true;
  int* probe = new int(1);
  g_counting = false;
  delete probe;
  REQUIRE(g_allocations.load() == 1);
  g_allocations = 0;

  Prediction p[4];
  g_counting = true;
  p[0] = predictor.predict(c, 30.0);          // window DEM, rough floor
  c.layer = 1;
  c.substrate = Substrate::previous_layer;
  p[1] = predictor.predict(c, 30.0);          // window DEM on its previous deposit
  p[2] = predictor.predict(c, 1e-6);          // fitted tier (no time)
  c.segments[0].speed_mm_s = -5;
  p[3] = predictor.predict(c, 30.0);          // refused
  g_counting = false;
  REQUIRE(g_allocations.load() == 0);
  REQUIRE(p[0].fidelity == Fidelity::window_dem);
  REQUIRE(p[1].fidelity == Fidelity::window_dem);
  REQUIRE(p[2].fidelity == Fidelity::fitted);
  REQUIRE(p[3].error == PredictError::invalid_commands);
}
