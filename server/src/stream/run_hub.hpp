#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "stream/stream_encoder.hpp"
#include "tauex/core/events.hpp"

namespace tauex::server {

/// The frames waiting for one stream client, bounded. Thread-safe: the hub fills it from the
/// run's thread, the client's socket drains it. When a live frame would exceed the bound, the
/// hub replaces the whole backlog with `resync` + a fresh snapshot, so a slow client costs a
/// bounded amount of memory and never blocks the run or other clients.
class ClientQueue {
 public:
  /// \param max_live_frames live frames that may wait (the snapshot does not count).
  /// \param on_ready called (without locks held) when frames became available.
  ClientQueue(std::size_t max_live_frames, std::function<void()> on_ready);

  /// Adds a live frame; false (nothing added) when the bound is reached.
  bool push(FramePtr frame);
  /// Drops everything queued and queues `frames` instead (not counted against the bound).
  void replace(std::vector<FramePtr> frames);
  /// The next frame, or nullptr when empty.
  FramePtr pop();
  std::size_t size() const;
  std::size_t resyncs() const;
  /// Calls on_ready (used by the hub after pushing, outside its own lock).
  void notify() const;

 private:
  mutable std::mutex mutex_;
  std::deque<FramePtr> frames_;
  std::size_t live_ = 0;  ///< live frames among frames_ (counted against the bound)
  std::size_t base_ = 0;  ///< snapshot frames at the front of frames_
  std::size_t max_live_;
  std::size_t resyncs_ = 0;
  std::function<void()> on_ready_;
};

/// Identity of a run for the stream's `hello`.
struct StreamInfo {
  std::string run_id;
  std::string robot;
  std::string scene;
  std::string algorithm;
  double map_resolution = 0.0;  ///< [m]
  double map_min[3] = {0, 0, 0};
  double map_max[3] = {0, 0, 0};
};

/// The live picture of one run and its stream clients. Receives the run's events (as the
/// run's EventSink), keeps what a late joiner needs (voxel states, last robot state, metrics,
/// status) and fans frames out in order with sequence numbers. A client joining at any time
/// gets `hello`, a `snapshot` as of sequence N (text + binary voxel set), then live frames
/// N+1, N+2, ... — the same picture as a client that watched from the start.
class RunHub : public EventSink {
 public:
  explicit RunHub(StreamInfo info);

  void onEvent(const Event& event) override;
  /// Publishes a `status` message (queued, running, succeeded, ...) with an optional progress.
  void publishStatus(RunStatus status, double progress);

  /// Queues hello + snapshot for the client and adds it to the live fan-out.
  void subscribe(const std::shared_ptr<ClientQueue>& client);
  void unsubscribe(const ClientQueue* client);

  /// Sequence number of the last live frame.
  std::uint64_t lastSeq() const;
  /// Every known voxel with its current state, in key order.
  std::vector<VoxelChange> voxels() const;
  std::size_t clientCount() const;
  const StreamInfo& info() const { return info_; }

  /// A place among the run's viewers, taken before the WebSocket handshake and given back when
  /// it is destroyed (the viewer left, or its handshake failed). Counting places rather than
  /// subscribed clients keeps a cap exact when viewers join at once: a client subscribes only
  /// after its handshake, so two handshakes under way would both see room for one. The hub
  /// must outlive its seats.
  class ViewerSeat {
   public:
    explicit ViewerSeat(RunHub& hub) : hub_(hub) {}
    ~ViewerSeat();
    ViewerSeat(const ViewerSeat&) = delete;
    ViewerSeat& operator=(const ViewerSeat&) = delete;

   private:
    RunHub& hub_;
  };
  /// A seat if fewer than `max` are taken, else null.
  std::unique_ptr<ViewerSeat> takeSeat(std::size_t max);
  /// Seats taken now.
  std::size_t seatsTaken() const;

  /// What a finished run's stream shows besides its status, to keep with the run: the last
  /// robot sample, the metrics, the `finished` message and, as a binary voxel set (kind 2),
  /// every known voxel. {"robot", "metrics", "finished"} + the voxel frame bytes.
  std::pair<nlohmann::json, std::string> finalPicture() const;
  /// Restores a stored run's picture (finalPicture of the run that ended) into a new hub,
  /// without publishing anything; its snapshot then shows what viewers of the run last saw.
  /// \throws tauex::Error invalid_argument when the voxel bytes are not a voxel frame.
  void restorePicture(const nlohmann::json& state, std::string_view voxel_frame);

 private:
  std::vector<FramePtr> snapshotLocked(const char* first_type) const;
  void publishLocked(std::vector<FramePtr> frames,
                     std::vector<std::shared_ptr<ClientQueue>>& ready);
  std::vector<VoxelChange> voxelsLocked() const;

  StreamInfo info_;
  mutable std::mutex mutex_;
  std::uint64_t seq_ = 0;
  std::map<std::array<std::uint16_t, 3>, VoxelState> voxels_;  ///< octree key → state
  nlohmann::json robot_ = nullptr;                             ///< last joint sample {t, q}
  nlohmann::json metrics_ = nlohmann::json::object();
  nlohmann::json finished_ = nullptr;
  RunStatus status_ = RunStatus::kQueued;
  double progress_ = 0.0;
  std::vector<std::weak_ptr<ClientQueue>> clients_;
  std::size_t seats_ = 0;  ///< ViewerSeats alive
};

}  // namespace tauex::server
