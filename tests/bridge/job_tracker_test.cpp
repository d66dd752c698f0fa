// Tests of bridge/job_tracker: the layer-order rules, the set-points in force, and how a pass
// with set-point changes becomes the segments the model is asked about.
#include <catch2/catch.hpp>

#include "bridge/job_tracker.hpp"
#include "tests/bridge/printer_messages.hpp"

using namespace recoat::bridge;
using namespace recoat::bridge::test;

namespace {

constexpr std::int64_t kSecond = 1'000'000;

// One whole layer of 180 mm at 160 mm/s (1.125 s), starting at t.
Decision layer(JobTracker& t, const std::string& job, int L, std::int64_t at) {
  t.take(speed(job, L, 160, at));
  REQUIRE(t.take(pass_start(job, L, at + 100'000)).accepted);
  return t.take(pass_end(job, L, at + 100'000 + 1'125'000));
}

}  // namespace

TEST_CASE("A pass at one set-point is one segment of the pass length", "[bridge][job_tracker]") {
  JobTracker t;
  CHECK(t.take(speed("j", 0, 160, kT0)).accepted);
  CHECK(t.take(vibration("j", 0, 100, 0.05, kT0)).accepted);
  CHECK(t.take(pass_start("j", 0, kT0 + 1000)).accepted);
  Decision d = t.take(pass_end("j", 0, kT0 + 1000 + 1'125'000));
  REQUIRE(d.accepted);
  REQUIRE(d.pass);
  const auto& c = d.pass->commands;
  CHECK(d.pass->new_job);
  CHECK(c.layer == 0);
  CHECK(c.substrate == recoat::firmware::Substrate::rough_floor);
  CHECK(c.thickness_mm == 0.28);
  CHECK(c.silica_mass_fraction == 0.3);
  REQUIRE(c.segment_count == 1);
  CHECK(c.segments[0].length_mm == Approx(180));
  CHECK(c.segments[0].speed_mm_s == 160);
  CHECK(c.segments[0].frequency_Hz == 100);
  CHECK(c.segments[0].amplitude_mm == 0.05);
}

TEST_CASE("Set-point changes during a pass split it by the travel at each speed", "[bridge][job_tracker]") {
  JobTracker t;
  t.take(speed("j", 0, 200, kT0));
  t.take(vibration("j", 0, 100, 0.05, kT0));
  t.take(pass_start("j", 0, kT0));
  // 0.45 s at 200 mm/s = 90 mm, then 0.75 s at 120 mm/s = 90 mm: two equal halves.
  CHECK(t.take(speed("j", 0, 120, kT0 + 450'000)).accepted);
  CHECK(t.take(speed("j", 0, 120, kT0 + 500'000)).accepted);  // the same value: no new stretch
  Decision d = t.take(pass_end("j", 0, kT0 + 1'200'000));
  REQUIRE(d.pass);
  const auto& c = d.pass->commands;
  REQUIRE(c.segment_count == 2);
  CHECK(c.segments[0].speed_mm_s == 200);
  CHECK(c.segments[0].length_mm == Approx(90));
  CHECK(c.segments[1].speed_mm_s == 120);
  CHECK(c.segments[1].length_mm == Approx(90));
  CHECK(c.pass_length_mm() == Approx(180));
}

TEST_CASE("Set-points persist from one layer to the next", "[bridge][job_tracker]") {
  JobTracker t;
  layer(t, "j", 0, kT0);
  t.take(vibration("j", 1, 150, 0.08, kT0 + 5 * kSecond));
  t.take(pass_start("j", 1, kT0 + 6 * kSecond));
  Decision d = t.take(pass_end("j", 1, kT0 + 7 * kSecond));
  REQUIRE(d.pass);
  CHECK_FALSE(d.pass->new_job);
  CHECK(d.pass->commands.substrate == recoat::firmware::Substrate::previous_layer);
  CHECK(d.pass->commands.segments[0].speed_mm_s == 160);  // from layer 0
  CHECK(d.pass->commands.segments[0].frequency_Hz == 150);
}

TEST_CASE("A stretch under 1 % of the pass is folded into its neighbour", "[bridge][job_tracker]") {
  JobTracker t;
  t.take(speed("j", 0, 160, kT0));
  t.take(pass_start("j", 0, kT0));
  t.take(speed("j", 0, 120, kT0 + 1'120'000));  // 5 ms before the end: 0.6 mm of 180
  Decision d = t.take(pass_end("j", 0, kT0 + 1'125'000));
  REQUIRE(d.pass);
  REQUIRE(d.pass->commands.segment_count == 1);
  CHECK(d.pass->commands.segments[0].speed_mm_s == 160);
  CHECK(d.pass->commands.segments[0].length_mm == Approx(180));
}

TEST_CASE("More stretches than the model takes are refused, the pass keeps its first eight", "[bridge][job_tracker]") {
  JobTracker t;
  t.take(speed("j", 0, 100, kT0));
  t.take(pass_start("j", 0, kT0));
  for (int i = 1; i < recoat::firmware::kMaxSegments; ++i)
    REQUIRE(t.take(speed("j", 0, 100 + 10 * i, kT0 + i * 100'000)).accepted);
  Decision too_many = t.take(speed("j", 0, 500, kT0 + 900'000));
  CHECK_FALSE(too_many.accepted);
  CHECK(too_many.reason == RejectReason::too_many_setpoints);
  Decision d = t.take(pass_end("j", 0, kT0 + 1'000'000));
  REQUIRE(d.pass);
  CHECK(d.pass->commands.segment_count == recoat::firmware::kMaxSegments);
  CHECK(d.pass->commands.segments[7].speed_mm_s == 170);
}

TEST_CASE("Layer order: duplicates, older layers and gaps are refused with their reasons", "[bridge][job_tracker]") {
  JobTracker t;
  layer(t, "j", 0, kT0);
  layer(t, "j", 1, kT0 + 6 * kSecond);
  const std::int64_t at = kT0 + 12 * kSecond;

  Decision dup = t.take(pass_start("j", 1, at));
  CHECK(dup.reason == RejectReason::duplicate_layer);
  CHECK_THAT(dup.detail, Catch::Contains("layer 1"));
  CHECK(t.take(pass_start("j", 0, at)).reason == RejectReason::out_of_order_layer);
  Decision gap = t.take(pass_start("j", 3, at));
  CHECK(gap.reason == RejectReason::skipped_layer);
  CHECK_THAT(gap.detail, Catch::Contains("layer 2 is missing"));
  CHECK(t.take(pass_end("j", 1, at)).reason == RejectReason::duplicate_layer);
  CHECK(t.take(pass_end("j", 2, at)).reason == RejectReason::pass_not_open);

  // The expected layer is still taken after the refusals.
  CHECK(t.take(pass_start("j", 2, at)).accepted);
  CHECK(t.take(pass_start("j", 2, at + 1)).reason == RejectReason::duplicate_layer);
  CHECK(t.take(pass_end("j", 2, at + kSecond)).accepted);
  CHECK(t.last_layer() == 2);
}

TEST_CASE("Two layers in order after a gap resynchronise the job", "[bridge][job_tracker]") {
  JobTracker t;
  layer(t, "j", 0, kT0);
  const std::int64_t at = kT0 + 6 * kSecond;
  CHECK(t.take(pass_start("j", 5, at)).reason == RejectReason::skipped_layer);  // 1..4 lost
  Decision resync = t.take(pass_start("j", 6, at + 6 * kSecond));
  CHECK(resync.accepted);
  REQUIRE(resync.notes.size() == 1);
  CHECK(resync.notes[0].kind == "resynchronised");
  Decision end = t.take(pass_end("j", 6, at + 7 * kSecond));
  REQUIRE(end.pass);
  CHECK(end.pass->commands.layer == 6);
}

TEST_CASE("Set-points must name the open layer, or the next one between passes", "[bridge][job_tracker]") {
  JobTracker t;
  layer(t, "j", 0, kT0);
  const std::int64_t at = kT0 + 6 * kSecond;
  CHECK(t.take(speed("j", 3, 160, at)).reason == RejectReason::wrong_layer);
  CHECK(t.take(speed("j", 1, 120, at)).accepted);
  t.take(pass_start("j", 1, at));
  CHECK(t.take(speed("j", 2, 120, at)).reason == RejectReason::wrong_layer);
  CHECK(t.take(speed("other", 1, 120, at)).reason == RejectReason::wrong_job);
  CHECK(t.take(pass_end("other", 1, at)).reason == RejectReason::wrong_job);
  Decision end = t.take(pass_end("j", 1, at - 1));
  CHECK(end.reason == RejectReason::out_of_range);  // ends before it starts
  CHECK(t.take(pass_end("j", 1, at + kSecond)).accepted);
}

TEST_CASE("A lost PASS_END abandons its layer; a new job starts fresh", "[bridge][job_tracker]") {
  JobTracker t;
  layer(t, "j", 0, kT0);
  t.take(pass_start("j", 1, kT0 + 6 * kSecond));
  Decision next = t.take(pass_start("j", 2, kT0 + 12 * kSecond));
  CHECK(next.accepted);
  REQUIRE_FALSE(next.notes.empty());
  CHECK(next.notes[0].kind == "pass_abandoned");
  CHECK(t.take(pass_end("j", 2, kT0 + 13 * kSecond)).pass);

  Decision other = t.take(pass_start("job-2", 0, kT0 + 20 * kSecond));
  CHECK(other.accepted);
  CHECK(t.job_id() == "job-2");
  Decision first = t.take(pass_end("job-2", 0, kT0 + 21 * kSecond));
  REQUIRE(first.pass);
  CHECK(first.pass->new_job);
}

TEST_CASE("A bridge joining a job mid-way takes its first layer as it comes", "[bridge][job_tracker]") {
  JobTracker t;
  t.take(speed("j", 17, 160, kT0));
  Decision d = t.take(pass_start("j", 17, kT0));
  CHECK(d.accepted);
  REQUIRE(d.notes.size() == 1);
  CHECK_THAT(d.notes[0].detail, Catch::Contains("joined job j at layer 17"));
  Decision end = t.take(pass_end("j", 17, kT0 + kSecond));
  REQUIRE(end.pass);
  CHECK(end.pass->commands.substrate == recoat::firmware::Substrate::previous_layer);
}

TEST_CASE("A resumed job goes on after its last committed layer", "[bridge][job_tracker]") {
  JobTracker t;
  t.resume("j", 9);
  CHECK(t.take(pass_start("j", 9, kT0)).reason == RejectReason::duplicate_layer);
  CHECK(t.take(speed("j", 10, 160, kT0)).accepted);
  CHECK(t.take(pass_start("j", 10, kT0)).accepted);
  Decision end = t.take(pass_end("j", 10, kT0 + kSecond));
  REQUIRE(end.pass);
  CHECK_FALSE(end.pass->new_job);
}

TEST_CASE("A pass before any speed set-point is passed but not predicted", "[bridge][job_tracker]") {
  JobTracker t;
  t.take(pass_start("j", 0, kT0));
  Decision end = t.take(pass_end("j", 0, kT0 + kSecond));
  CHECK(end.accepted);
  CHECK_FALSE(end.pass);
  REQUIRE(end.notes.size() == 1);
  CHECK(end.notes[0].kind == "not_predicted");
}
