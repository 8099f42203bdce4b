#include "hppm/server/dedupe_window.hpp"

namespace hppm::server {

DedupeWindow::DedupeWindow(std::size_t window, std::size_t max_clients)
    : window_(window == 0 ? 1 : window), max_clients_(max_clients == 0 ? 1 : max_clients) {}

bool DedupeWindow::firstTime(const RequestId& id) {
  std::lock_guard lock(mutex_);
  auto it = clients_.find(id.client);
  if (it == clients_.end()) {
    if (clients_.size() >= max_clients_) {
      clients_.erase(lru_.back());
      lru_.pop_back();
    }
    lru_.push_front(id.client);
    it = clients_.emplace(id.client, PerClient{}).first;
    it->second.lru = lru_.begin();
  } else {
    lru_.splice(lru_.begin(), lru_, it->second.lru);
  }
  PerClient& pc = it->second;
  if (!pc.seqs.insert(id.seq).second) return false;
  pc.order.push_back(id.seq);
  if (pc.order.size() > window_) {
    pc.seqs.erase(pc.order.front());
    pc.order.pop_front();
  }
  return true;
}

std::size_t DedupeWindow::clientsTracked() const {
  std::lock_guard lock(mutex_);
  return clients_.size();
}

}  // namespace hppm::server
