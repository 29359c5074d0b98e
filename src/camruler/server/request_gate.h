// A bounded worker pool in front of the measurement: at most `workers` jobs run at once, at most
// `max_waiting` more wait for a turn (first come, first served), and a request beyond that, or one
// that waited longer than its timeout, is turned away (HTTP 503) instead of piling up memory.
//
//   RequestGate gate({.workers = 2, .max_waiting = 8});
//   if (auto turn = gate.enter(std::chrono::seconds(60))) run_job();  // turn released at scope end
//   else reply_busy();
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace camruler::server {

struct RequestGateOptions {
  int workers = 2;      // jobs running at once (>= 1)
  int max_waiting = 8;  // jobs queued behind them (>= 0)
};

class RequestGate {
 public:
  // Held while a job runs; releases its place on destruction. Movable, not copyable.
  class Turn {
   public:
    Turn(Turn&& other) noexcept : gate_(other.gate_) { other.gate_ = nullptr; }
    Turn& operator=(Turn&&) = delete;
    Turn(const Turn&) = delete;
    ~Turn();

   private:
    friend class RequestGate;
    explicit Turn(RequestGate* gate) : gate_(gate) {}
    RequestGate* gate_;
  };

  enum class Refusal { kQueueFull, kTimedOut };

  explicit RequestGate(RequestGateOptions options);

  // Waits for a free worker up to `timeout`. nullopt: refused, and `why` (if given) says why.
  std::optional<Turn> enter(std::chrono::milliseconds timeout, Refusal* why = nullptr);

  int running() const;
  int waiting() const;
  const RequestGateOptions& options() const { return options_; }

 private:
  void leave();

  RequestGateOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable turn_free_;
  int running_ = 0;
  // Tickets of the waiting requests in arrival order: only the front one may take a free worker,
  // so a newcomer cannot overtake a request that waits.
  std::deque<uint64_t> queue_;
  uint64_t next_ticket_ = 0;
};

}  // namespace camruler::server
