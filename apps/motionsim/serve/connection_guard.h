#pragma once
// Slow clients cannot hold a worker: every connection of the server gets at
// most `limit` to deliver a request (headers and body) and, after its
// handler, to take the response and send the next request; past that it is
// shut down, which ends the worker's blocked read or write at once.
//
// Why this is here: cpp-httplib 0.11 (Debian bookworm's) times out each
// recv() and send() (5 s), not a whole request, so a client sending one
// byte every few seconds would keep a worker for hours, and it hands no
// socket to the application. The guard finds the server's connections
// itself (the process's sockets whose local port is the server's and that
// have a peer) and learns from the handlers, by peer address, which
// connection is being answered (never cut: a search may take long). A
// connection still waiting for a worker is not being read yet: its time
// starts when a worker takes it (the youngest `queued()` connections are
// the ones waiting, the queue being first in, first out).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace motionsim::cli::serve {

class ConnectionGuard {
 public:
  ConnectionGuard(int port, std::chrono::milliseconds limit);
  ~ConnectionGuard();  // stops the watch
  ConnectionGuard(const ConnectionGuard&) = delete;
  ConnectionGuard& operator=(const ConnectionGuard&) = delete;

  // Held by a handler while it answers the connection from `peer`
  // ("address:port", as httplib's req.remote_addr and remote_port give it).
  class Answering {
   public:
    Answering(ConnectionGuard& guard, std::string peer);
    ~Answering();
    Answering(const Answering&) = delete;
    Answering& operator=(const Answering&) = delete;

   private:
    ConnectionGuard& guard_;
    std::string peer_;
  };

  std::uint64_t cut() const;  // connections shut down so far

  // Counts connections accepted but not yet taken by a worker; the server's
  // task queue calls these.
  void queued() { ++waiting_; }
  void taken() { --waiting_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Connection {
    std::uint64_t inode = 0;
    std::string peer;
    Clock::time_point seen;
    bool cut = false;
  };
  void watch();
  void sweep();

  const int port_;
  const std::chrono::milliseconds limit_;
  mutable std::mutex mutex_;
  std::map<std::string, int> answering_;               // peer -> handlers running
  std::map<std::string, Clock::time_point> answered_;  // peer -> when its last handler ended
  std::map<int, Connection> connections_;              // by file descriptor (watch thread only)
  std::uint64_t cut_ = 0;
  std::atomic<long> waiting_{0};
  bool stop_ = false;
  std::condition_variable wake_;
  std::thread thread_;
};

}  // namespace motionsim::cli::serve
