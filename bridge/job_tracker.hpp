// The job as the bridge follows it: which job and layer are on, whether a pass is open, the
// set-points in force, and the rules on layer order. It turns a stream of checked printer
// messages into decisions (accepted, or rejected with a reason) and, at each PASS_END, one
// completed pass with the LayerCommands the model is asked about.
//
// Plain state, no threads, no I/O: the bridge calls take() on its message thread; the tests
// drive it directly. The rules (docs/cli.md, "recoat bridge"):
//  - set-points (speed, vibration) persist until changed, as a controller's set-points do;
//    one for the open pass that changes a value starts a new stretch of the pass at its utime;
//  - a job's layers come in order: a repeated layer is a duplicate, an older one out of order,
//    a later one after a gap is skipped; two in order after a gap resynchronise (UDP can lose a
//    message, and shadow mode must not stall for the rest of the job);
//  - a bridge that joins a job it has no record of takes its first layer as it comes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bridge/message_check.hpp"
#include "firmware_model/predictor.hpp"

namespace recoat::bridge {

struct CompletedPass {
  std::string job_id;
  std::string sand_lot;
  firmware::LayerCommands commands;
  bool new_job = false;              // the first pass of a job this bridge follows: reset the model
  std::int64_t pass_start_utime = 0;
  std::int64_t pass_end_utime = 0;
};

// A note on the job that is not a rejection ("joined", "resumed", "resynchronised",
// "pass_abandoned", "not_predicted"): logged as an event.
struct JobNote {
  std::string kind;
  std::string detail;
};

struct Decision {
  bool accepted = false;
  RejectReason reason = RejectReason::undecodable;
  std::string detail;                   // when rejected
  std::optional<CompletedPass> pass;    // at an accepted PASS_END with a speed known
  std::vector<JobNote> notes;
};

class JobTracker {
 public:
  // After a restart: the job the log says was on and its last committed layer.
  void resume(const std::string& job_id, std::int32_t last_layer);

  Decision take(const PrinterMessage& message);

  const std::string& job_id() const { return job_id_; }
  std::int32_t last_layer() const { return last_layer_; }
  bool pass_open() const { return open_; }

 private:
  struct Setpoint {
    std::int64_t utime = 0;
    double speed_mm_s = 0;
    double frequency_Hz = 0;
    double amplitude_mm = 0;
  };

  Decision take_speed(const recoat_msgs::lcmt_recoater_speed& m);
  Decision take_vibration(const recoat_msgs::lcmt_recoater_vibration& m);
  Decision take_pass_start(const recoat_msgs::lcmt_layer_command& m);
  Decision take_pass_end(const recoat_msgs::lcmt_layer_command& m);
  // Shared by speed and vibration: which job/layer a set-point may name.
  bool setpoint_target_ok(const std::string& job_id, std::int32_t layer, Decision& d) const;
  // Applies a changed set-point; during an open pass it starts a new stretch.
  bool apply_setpoint(Setpoint next, Decision& d);
  CompletedPass close_pass(std::int64_t end_utime);

  std::string job_id_;               // the job followed; empty before the first
  std::int32_t last_layer_ = -1;     // last layer whose pass ended (or resumed from the log)
  bool job_has_history_ = false;     // last_layer_ is known (a pass ended, or resumed)
  std::int32_t skipped_layer_ = -2;  // the last layer rejected as skipped (resynchronise on the next)

  bool open_ = false;
  bool open_new_job_ = false;
  recoat_msgs::lcmt_layer_command open_start_;
  std::vector<Setpoint> stretches_;  // the open pass's stretches (first at PASS_START), <= kMaxSegments

  bool have_speed_ = false;          // a speed set-point has come (set-points outlast jobs, as a machine's do)
  Setpoint current_;                 // the set-points in force
};

}  // namespace recoat::bridge
