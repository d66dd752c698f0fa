// The bridge's logic, the same for a live printer (live_loop.hpp) and a replayed log
// (replay.hpp): every printer message goes through handle(), which checks it
// (message_check.hpp), follows the job (job_tracker.hpp), queues what is to be logged and, at
// each PASS_END, queues the layer for prediction.
//
// Three threads, so that a slow prediction or a slow disk never delays message handling:
//  - the caller's (the message thread): handle() and status() only; no model, no SQLite;
//  - the prediction thread: asks the Predictor, publishes POROSITY_PREDICTION, hands the layer
//    to the log;
//  - the log thread: writes queued records to the JobLog in batches (one transaction each, so a
//    layer is in the log whole or not at all), retries after a failure (read-only, disk full)
//    and reports it in the status while the bridge goes on predicting.
// Both queues are bounded: a flood costs drops that are counted (status `dropped`) and logged,
// never unbounded memory. A replay sets wait_when_full so that nothing is dropped.
#pragma once

#include <array>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <recoat_msgs/lcmt_recoat_bridge_status.hpp>

#include "bridge/job_log.hpp"
#include "bridge/job_tracker.hpp"
#include "bridge/log_records.hpp"
#include "bridge/message_check.hpp"
#include "bridge/shadow_publisher.hpp"
#include "firmware_model/predictor.hpp"

namespace recoat::bridge {

struct BridgeSettings {
  // Wall time the model may take per layer. A layer's next pass starts after the printhead's
  // pass over the bed, several seconds at bench scale (tools/demo_printer), so 2 s leaves the
  // window DEM (p99 0.41 s, docs/accuracy.md) room and still answers before the next layer.
  double deadline_s = 2.0;
  CheckLimits limits;
  std::size_t prediction_queue_capacity = 32;   // layers waiting for the model
  std::size_t log_queue_capacity = 200000;      // records waiting for the disk (~100 B each)
  bool wait_when_full = false;                  // replay: block handle() instead of dropping
  std::string model_name = "realtime";          // written beside each prediction
};

// One predicted layer, as replay reports it.
struct LayerOutcome {
  std::string job_id;
  std::int32_t layer = 0;
  firmware::Prediction prediction;
};

struct BridgeCounts {
  std::int64_t accepted = 0;
  std::int64_t rejected = 0;
  std::array<std::int64_t, kRejectReasonCount> rejected_by_reason{};
  std::int64_t predictions = 0;
  std::int64_t dropped_layers = 0;    // layers not predicted for lack of queue space
  std::int64_t dropped_records = 0;   // log records not written for lack of queue space
  std::int64_t committed_layers = 0;  // layers in the log
  std::int64_t shadow_refusals = 0;   // publishes refused on printer channels (must stay 0)
};

class ShadowBridge {
 public:
  // `log` and `publisher` may be null (no database / no LCM output). With a log, the bridge
  // resumes the latest job in it. `on_committed` (optional) is called on the log thread after
  // each layer's transaction has committed.
  ShadowBridge(firmware::Predictor& predictor, JobLog* log, ShadowPublisher* publisher, BridgeSettings settings,
               std::function<void(const LayerRecord&)> on_committed = {});
  ~ShadowBridge();
  ShadowBridge(const ShadowBridge&) = delete;
  ShadowBridge& operator=(const ShadowBridge&) = delete;

  // One message as received on `channel` at `received_utime` (wall clock live, the log's clock
  // in a replay). Never throws for bad input: that is a rejection with its reason.
  void handle(std::string_view channel, const void* data, std::size_t size, std::int64_t received_utime);

  // Logs a note that is not about one message (a start, a log that could not be opened, ...).
  void note(std::int64_t received_utime, std::string kind, std::string detail);

  // The log could not be opened (`reason` says why): the status reports it as degraded health
  // for as long as the bridge runs, and the bridge goes on predicting.
  void set_log_unavailable(std::string reason);

  // Waits until every queued prediction and log write is done.
  void finish();

  BridgeCounts counts() const;
  // The status message (RECOAT_BRIDGE_STATUS) as of `now_utime`.
  recoat_msgs::lcmt_recoat_bridge_status status(std::int64_t now_utime) const;
  std::vector<LayerOutcome> outcomes() const;
  // Wall time handle() took per message, seconds (the latest 2^17 messages), apart from a
  // replay's wait for room in the prediction queue (wait_when_full), which is the model's time.
  std::vector<double> handling_times_s() const;
  std::string log_health() const;  // empty when the log is writing fine

 private:
  struct PendingLayer {
    CompletedPass pass;
    std::int64_t received_utime = 0;
  };

  void push_log(LogRecord record, bool essential = false);
  // An event row; `about` (may be null) gives its job and layer.
  void log_event(std::int64_t received_utime, std::string_view channel, const CheckedMessage* about, std::string kind,
                 std::string reason, std::string detail, bool essential);
  void reject(const CheckedMessage& checked, std::string_view channel, RejectReason reason,
              const std::string& detail, std::int64_t received_utime);
  void prediction_loop();
  void log_loop();

  firmware::Predictor& predictor_;
  JobLog* log_;
  ShadowPublisher* publisher_;
  BridgeSettings settings_;
  std::function<void(const LayerRecord&)> on_committed_;

  JobTracker tracker_;  // message thread only

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable work_ready_;    // the prediction queue or the log queue has work
  std::condition_variable space_ready_;   // a queue has room (wait_when_full), or work is done
  std::deque<PendingLayer> pending_layers_;
  bool predicting_ = false;
  std::deque<LogRecord> pending_records_;
  bool writing_ = false;
  bool stopping_ = false;
  BridgeCounts counts_;
  std::string job_id_;
  std::int32_t last_predicted_layer_ = -1;
  std::string log_health_;
  std::vector<LayerOutcome> outcomes_;
  std::vector<double> handling_s_;
  std::size_t handling_next_ = 0;

  std::thread prediction_thread_;
  std::thread log_thread_;
};

}  // namespace recoat::bridge
