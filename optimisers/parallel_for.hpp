#pragma once
// body(0) .. body(count - 1) on up to `threads` threads (the calling one among them), each index
// taken once from a shared counter, so that uneven costs balance. Returns when all are done.
// The first exception a body throws is rethrown here after every thread has joined (the other
// indices still run). Results must go to per-index slots, so that they do not depend on the
// number of threads.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace vsopt::optimisers {

template <class Body>
void ParallelFor(std::size_t count, int threads, Body&& body) {
  std::exception_ptr error;
  std::mutex error_mutex;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < count; k = next++) {
      try {
        body(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int n = std::clamp<int>(threads, 1, static_cast<int>(std::max<std::size_t>(count, 1)));
  {
    std::vector<std::jthread> helpers;
    helpers.reserve(static_cast<std::size_t>(n - 1));
    for (int t = 1; t < n; ++t) helpers.emplace_back(work);
    work();
  }  // joins
  if (error) std::rethrow_exception(error);
}

// body(begin, end) on contiguous parts of [0, count), one per thread (at most `threads`), part p
// being [count p / parts, count (p + 1) / parts): each part can be one batch of an objective
// (Objective::EvaluateBatch), and the split depends only on count and threads. The exception of
// the first part that threw, in part order, is rethrown after every part has run, so which one
// does not depend on the threads' timing.
template <class Body>
void ParallelParts(std::size_t count, int threads, Body&& body) {
  const std::size_t parts =
      std::min<std::size_t>(count, static_cast<std::size_t>(std::max(threads, 1)));
  std::vector<std::exception_ptr> errors(parts);
  ParallelFor(parts, static_cast<int>(parts), [&](std::size_t p) {
    try {
      body(count * p / parts, count * (p + 1) / parts);
    } catch (...) {
      errors[p] = std::current_exception();
    }
  });
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace vsopt::optimisers
