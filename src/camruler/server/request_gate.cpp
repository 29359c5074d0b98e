#include "camruler/server/request_gate.h"

#include <algorithm>

namespace camruler::server {

RequestGate::Turn::~Turn() {
  if (gate_) gate_->leave();
}

RequestGate::RequestGate(RequestGateOptions options) : options_(options) {
  options_.workers = std::max(1, options_.workers);
  options_.max_waiting = std::max(0, options_.max_waiting);
}

std::optional<RequestGate::Turn> RequestGate::enter(std::chrono::milliseconds timeout,
                                                    Refusal* why) {
  std::unique_lock lock(mutex_);
  if (queue_.empty() && running_ < options_.workers) {
    ++running_;
    return Turn(this);
  }
  if (int(queue_.size()) >= options_.max_waiting) {
    if (why) *why = Refusal::kQueueFull;
    return std::nullopt;
  }
  const uint64_t ticket = next_ticket_++;
  queue_.push_back(ticket);
  const bool got = turn_free_.wait_for(
      lock, timeout, [&] { return queue_.front() == ticket && running_ < options_.workers; });
  queue_.erase(std::find(queue_.begin(), queue_.end(), ticket));
  // Whoever is now at the front may be able to go (a worker may be free already).
  turn_free_.notify_all();
  if (!got) {
    if (why) *why = Refusal::kTimedOut;
    return std::nullopt;
  }
  ++running_;
  return Turn(this);
}

void RequestGate::leave() {
  {
    std::lock_guard lock(mutex_);
    --running_;
  }
  turn_free_.notify_all();
}

int RequestGate::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

int RequestGate::waiting() const {
  std::lock_guard lock(mutex_);
  return int(queue_.size());
}

}  // namespace camruler::server
