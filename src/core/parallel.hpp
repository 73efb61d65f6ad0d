// Library-internal: the one way libtorrt splits a pass over many items between threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace torrt::detail {

/// Threads for a pass over `n` items: two (fewer if the machine has one core) from `min_items` on,
/// one below, where starting a thread costs more than it saves.
inline unsigned passThreads(std::size_t n, std::size_t min_items) {
  return n >= min_items ? std::max(1u, std::min(2u, std::thread::hardware_concurrency())) : 1u;
}

/// The half-open share [lo, hi) of `n` items that thread `t` of `threads` takes.
struct Share {
  std::size_t lo, hi;
};
inline Share shareOf(std::size_t n, unsigned t, unsigned threads) {
  return {n * t / threads, n * (t + 1) / threads};
}

/// Calls f(t) for t = 0 .. threads - 1, t = 0 on the calling thread, and returns when all have
/// ended. An exception thrown by any call is rethrown here (the first one, by thread number).
template <class F>
void runThreads(unsigned threads, F&& f) {
  std::vector<std::exception_ptr> failed(threads);
  const auto guarded = [&](unsigned t) {
    try {
      f(t);
    } catch (...) {
      failed[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  std::vector<unsigned> here = {0};  // the shares run on this thread (also any no thread could start for)
  for (unsigned t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(guarded, t);
    } catch (const std::system_error&) {
      here.push_back(t);
    }
  }
  if (threads > 0)
    for (unsigned t : here) guarded(t);
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace torrt::detail
