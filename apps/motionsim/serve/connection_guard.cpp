#include "serve/connection_guard.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <vector>

namespace motionsim::cli::serve {
namespace {

// "address:port" of a socket address, as httplib formats a peer.
std::string address_text(const sockaddr_storage& address, int* port) {
  char text[INET6_ADDRSTRLEN] = {};
  if (address.ss_family == AF_INET) {
    const auto& in = reinterpret_cast<const sockaddr_in&>(address);
    inet_ntop(AF_INET, &in.sin_addr, text, sizeof text);
    *port = ntohs(in.sin_port);
  } else {
    const auto& in6 = reinterpret_cast<const sockaddr_in6&>(address);
    inet_ntop(AF_INET6, &in6.sin6_addr, text, sizeof text);
    *port = ntohs(in6.sin6_port);
  }
  return text;
}

// The peer of `fd` when it is a connection accepted on `port`, else empty.
std::string server_connection_peer(int fd, int port) {
  sockaddr_storage local{};
  socklen_t length = sizeof local;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &length) != 0) return {};
  if (local.ss_family != AF_INET && local.ss_family != AF_INET6) return {};
  int local_port = 0;
  address_text(local, &local_port);
  if (local_port != port) return {};
  sockaddr_storage peer{};
  length = sizeof peer;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &length) != 0) return {};  // listening
  int peer_port = 0;
  const std::string address = address_text(peer, &peer_port);
  return address + ":" + std::to_string(peer_port);
}

}  // namespace

ConnectionGuard::ConnectionGuard(int port, std::chrono::milliseconds limit)
    : port_(port), limit_(limit), thread_([this] { watch(); }) {}

ConnectionGuard::~ConnectionGuard() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

ConnectionGuard::Answering::Answering(ConnectionGuard& guard, std::string peer)
    : guard_(guard), peer_(std::move(peer)) {
  std::lock_guard lock(guard_.mutex_);
  ++guard_.answering_[peer_];
}

ConnectionGuard::Answering::~Answering() {
  std::lock_guard lock(guard_.mutex_);
  if (--guard_.answering_[peer_] == 0) guard_.answering_.erase(peer_);
  guard_.answered_[peer_] = Clock::now();
}

std::uint64_t ConnectionGuard::cut() const {
  std::lock_guard lock(mutex_);
  return cut_;
}

void ConnectionGuard::watch() {
  const auto interval =
      std::min<std::chrono::milliseconds>(limit_ / 4, std::chrono::milliseconds(250));
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    sweep();
    lock.lock();
    wake_.wait_for(lock, interval, [&] { return stop_; });
  }
}

void ConnectionGuard::sweep() {
  const Clock::time_point now = Clock::now();
  std::set<int> open;
  if (DIR* dir = opendir("/proc/self/fd")) {
    while (const dirent* entry = readdir(dir)) {
      char* end = nullptr;
      const long fd = std::strtol(entry->d_name, &end, 10);
      if (end == entry->d_name || *end != '\0' || fd == dirfd(dir)) continue;
      struct stat info {};
      if (fstat(static_cast<int>(fd), &info) != 0 || !S_ISSOCK(info.st_mode)) continue;
      const std::string peer = server_connection_peer(static_cast<int>(fd), port_);
      if (peer.empty()) continue;
      open.insert(static_cast<int>(fd));
      Connection& c = connections_[static_cast<int>(fd)];
      if (c.inode != info.st_ino || c.peer != peer) c = Connection{info.st_ino, peer, now, false};
    }
    closedir(dir);
  }
  std::lock_guard lock(mutex_);
  // The connections waiting for a worker: the youngest ones not answered.
  // Seen in the same sweep, the later accepted has the higher descriptor
  // (a new descriptor is the lowest free one).
  std::vector<std::pair<int, Connection*>> idle;
  for (auto& [fd, c] : connections_) {
    if (open.count(fd) && !answering_.count(c.peer) && !c.cut) idle.emplace_back(fd, &c);
  }
  std::sort(idle.begin(), idle.end(), [](const auto& a, const auto& b) {
    return a.second->seen != b.second->seen ? a.second->seen > b.second->seen : a.first > b.first;
  });
  const std::size_t waiting = static_cast<std::size_t>(std::max(0L, waiting_.load()));
  for (std::size_t i = 0; i < idle.size() && i < waiting; ++i) idle[i].second->seen = now;
  for (auto it = connections_.begin(); it != connections_.end();) {
    if (!open.count(it->first)) {
      answered_.erase(it->second.peer);
      it = connections_.erase(it);
      continue;
    }
    Connection& c = it->second;
    if (!c.cut && !answering_.count(c.peer)) {
      Clock::time_point since = c.seen;
      if (const auto done = answered_.find(c.peer); done != answered_.end() && done->second > since)
        since = done->second;
      if (now - since > limit_) {
        // Re-check the descriptor is still this connection (not a new one
        // that took its number since the scan) before ending it.
        struct stat info {};
        if (fstat(it->first, &info) == 0 && info.st_ino == c.inode) {
          shutdown(it->first, SHUT_RDWR);
          c.cut = true;
          ++cut_;
        }
      }
    }
    ++it;
  }
}

}  // namespace motionsim::cli::serve
