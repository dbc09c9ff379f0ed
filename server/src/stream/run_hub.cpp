#include "stream/run_hub.hpp"

#include <algorithm>

#include "tauex/io/json_util.hpp"

namespace tauex::server {

ClientQueue::ClientQueue(std::size_t max_live_frames, std::function<void()> on_ready)
    : max_live_(max_live_frames), on_ready_(std::move(on_ready)) {}

bool ClientQueue::push(FramePtr frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_ >= max_live_) return false;
  frames_.push_back(std::move(frame));
  ++live_;
  return true;
}

void ClientQueue::replace(std::vector<FramePtr> frames) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!frames_.empty() || live_ > 0) ++resyncs_;
  frames_.assign(frames.begin(), frames.end());
  live_ = 0;
  base_ = frames_.size();
}

FramePtr ClientQueue::pop() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (frames_.empty()) return nullptr;
  FramePtr f = std::move(frames_.front());
  frames_.pop_front();
  if (base_ > 0) {
    --base_;
  } else {
    --live_;
  }
  return f;
}

std::size_t ClientQueue::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_.size();
}

std::size_t ClientQueue::resyncs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return resyncs_;
}

void ClientQueue::notify() const {
  if (on_ready_) on_ready_();
}

RunHub::RunHub(StreamInfo info) : info_(std::move(info)) {}

std::vector<FramePtr> RunHub::snapshotLocked(const char* first_type) const {
  nlohmann::json first = {{"type", first_type}, {"seq", seq_}};
  if (std::string(first_type) == "hello") {
    first.update({{"protocol", kStreamProtocolVersion},
                  {"run_id", info_.run_id},
                  {"robot", info_.robot},
                  {"scene", info_.scene},
                  {"algorithm", info_.algorithm},
                  {"map",
                   {{"resolution_m", info_.map_resolution},
                    {"min", {info_.map_min[0], info_.map_min[1], info_.map_min[2]}},
                    {"max", {info_.map_max[0], info_.map_max[1], info_.map_max[2]}}}}});
  }
  std::vector<FramePtr> frames = {textFrame(first)};
  frames.push_back(textFrame({{"type", "snapshot"},
                              {"seq", seq_},
                              {"status", runStatusName(status_)},
                              {"progress", progress_},
                              {"robot", robot_},
                              {"metrics", metrics_},
                              {"finished", finished_},
                              {"voxels", voxels_.size()}}));
  frames.push_back(std::make_shared<const Frame>(
      Frame{true, encodeVoxelFrame(FrameKind::kVoxelSnapshot, static_cast<std::uint32_t>(seq_),
                                   voxelsLocked())}));
  return frames;
}

void RunHub::publishLocked(std::vector<FramePtr> frames,
                           std::vector<std::shared_ptr<ClientQueue>>& ready) {
  // Frames carry consecutive sequence numbers already; deliver them to every live client.
  std::vector<FramePtr> resync;  // made for the first client that overflows
  auto it = clients_.begin();
  while (it != clients_.end()) {
    std::shared_ptr<ClientQueue> c = it->lock();
    if (!c) {
      it = clients_.erase(it);
      continue;
    }
    const bool fits = std::all_of(frames.begin(), frames.end(), [&](const FramePtr& f) {
      return c->push(f);
    });
    if (!fits) {
      if (resync.empty()) resync = snapshotLocked("resync");
      c->replace(resync);
    }
    ready.push_back(std::move(c));
    ++it;
  }
}

void RunHub::onEvent(const Event& event) {
  std::vector<std::shared_ptr<ClientQueue>> ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<FramePtr> frames;
    if (const auto* scan = std::get_if<ScanApplied>(&event)) {
      for (const auto& v : scan->changes) voxels_[{v.key[0], v.key[1], v.key[2]}] = v.state;
      frames.push_back(std::make_shared<const Frame>(
          Frame{true, encodeVoxelFrame(FrameKind::kVoxelChanges, static_cast<std::uint32_t>(++seq_),
                                       scan->changes)}));
      metrics_["step"] = scan->step;
      metrics_["t"] = scan->t;
      metrics_["volumes"] = volumesJson(scan->volumes);
    } else if (const auto* moved = std::get_if<RobotMoved>(&event)) {
      if (!moved->q.empty()) {
        const VecX& q = moved->q.back();
        robot_ = {{"t", moved->t.empty() ? 0.0 : moved->t.back()}, {"q", io::toJson(q)}};
      }
    } else if (const auto* energy = std::get_if<EnergySpent>(&event)) {
      metrics_["energy"] = energy->energy;
      metrics_["t"] = energy->t;
      metrics_["step"] = energy->step;
    } else if (const auto* done = std::get_if<Finished>(&event)) {
      metrics_["energy"] = done->energy;
      metrics_["volumes"] = volumesJson(done->volumes);
      metrics_["steps"] = done->steps;
    }
    nlohmann::json message = eventMessage(event, ++seq_);
    if (std::holds_alternative<Finished>(event)) finished_ = message;
    frames.push_back(textFrame(message));
    publishLocked(std::move(frames), ready);
  }
  for (const auto& c : ready) c->notify();
}

void RunHub::publishStatus(RunStatus status, double progress) {
  std::vector<std::shared_ptr<ClientQueue>> ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_ = status;
    progress_ = progress;
    publishLocked({textFrame({{"type", "status"},
                              {"seq", ++seq_},
                              {"status", runStatusName(status)},
                              {"progress", progress}})},
                  ready);
  }
  for (const auto& c : ready) c->notify();
}

void RunHub::subscribe(const std::shared_ptr<ClientQueue>& client) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    client->replace(snapshotLocked("hello"));
    clients_.push_back(client);
  }
  client->notify();
}

void RunHub::unsubscribe(const ClientQueue* client) {
  std::lock_guard<std::mutex> lock(mutex_);
  clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                [&](const std::weak_ptr<ClientQueue>& w) {
                                  const auto c = w.lock();
                                  return !c || c.get() == client;
                                }),
                 clients_.end());
}

std::uint64_t RunHub::lastSeq() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return seq_;
}

std::vector<VoxelChange> RunHub::voxels() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return voxelsLocked();
}

std::vector<VoxelChange> RunHub::voxelsLocked() const {
  std::vector<VoxelChange> out;
  out.reserve(voxels_.size());
  for (const auto& [key, state] : voxels_) out.push_back({{key[0], key[1], key[2]}, state});
  return out;
}

std::size_t RunHub::clientCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clients_.size();
}

RunHub::ViewerSeat::~ViewerSeat() {
  std::lock_guard<std::mutex> lock(hub_.mutex_);
  --hub_.seats_;
}

std::unique_ptr<RunHub::ViewerSeat> RunHub::takeSeat(std::size_t max) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (seats_ >= max) return nullptr;
  ++seats_;
  return std::make_unique<ViewerSeat>(*this);
}

std::size_t RunHub::seatsTaken() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return seats_;
}

std::pair<nlohmann::json, std::string> RunHub::finalPicture() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {{{"robot", robot_}, {"metrics", metrics_}, {"finished", finished_}},
          encodeVoxelFrame(FrameKind::kVoxelSnapshot, static_cast<std::uint32_t>(seq_),
                           voxelsLocked())};
}

void RunHub::restorePicture(const nlohmann::json& state, std::string_view voxel_frame) {
  const VoxelFrame frame = decodeVoxelFrame(voxel_frame);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& v : frame.voxels) voxels_[{v.key[0], v.key[1], v.key[2]}] = v.state;
  if (state.is_object()) {
    robot_ = state.value("robot", nlohmann::json());
    metrics_ = state.value("metrics", nlohmann::json::object());
    finished_ = state.value("finished", nlohmann::json());
  }
}

}  // namespace tauex::server
