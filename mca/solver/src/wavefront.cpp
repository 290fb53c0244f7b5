#include "cermet/mca/wavefront.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace cermet::mca {

Wavefront::Wavefront(std::vector<StageKind> kinds) {
  if (kinds.empty()) throw std::logic_error("cermet: a wavefront without stages");
  int lo = 0, hi = 0;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    if (k > 0) (kinds[k] == StageKind::Pair ? hi : lo) += 1;
    lo_.push_back(lo);
    hi_.push_back(hi);
  }
}

int Wavefront::threads_used(std::size_t chunks, int threads) const {
  // The items left at a boundary B are stage k on [B − hi_k, B + lo_k): they write chunks
  // [B − hi_max, B + lo_max) and read one chunk further on each side. A range of cone + 3 chunks
  // keeps the sets of two boundaries apart (no item claimed twice) and what they touch disjoint
  // (boundaries run concurrently).
  const std::size_t cone = std::size_t(lo_.back() + hi_.back());
  const std::size_t min_width = cone + 3;
  const long fit = long(chunks / min_width);
  return int(std::max(1L, std::min<long>(threads, fit)));
}

namespace {

using Clock = std::chrono::steady_clock;

/// Runs, in sweep order, the items (k, c) with c in [begin(k), end(k)).
template <class Begin, class End>
void sweep(StageList stages, const std::vector<int>& hi, long t_first, long t_last, Begin begin,
           End end, double* seconds) {
  for (long T = t_first; T <= t_last; ++T)
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const long c = T - hi[k];
      if (c < begin(k) || c >= end(k)) continue;
      const auto start = Clock::now();
      stages[k].run(std::size_t(c));
      seconds[k] += std::chrono::duration<double>(Clock::now() - start).count();
    }
}

}  // namespace

void Wavefront::run(StageList stages, std::size_t chunks, int threads,
                    double* stage_seconds) const {
  if (stages.size() != lo_.size()) throw std::logic_error("cermet: wavefront stage count");
  if (chunks == 0) return;
  const int used = threads_used(chunks, threads);
  const long n = long(chunks);
  const long hi_max = hi_.back(), lo_max = lo_.back();
  const std::size_t K = stages.size();
  const auto range_begin = [&](int t) { return n * t / used; };
#pragma omp parallel num_threads(used) if (used > 1)
  {
    const int t = omp_get_thread_num();
    const long L = range_begin(t), R = range_begin(t + 1);
    const bool below = t > 0, above = t + 1 < used;
    double* seconds = stage_seconds + std::size_t(t) * K;
    // Own items: those whose dependency cone stays inside [L, R).
    sweep(
        stages, hi_, L, R - 1 + hi_max, [&](std::size_t k) { return L + (below ? lo_[k] : 0); },
        [&](std::size_t k) { return R - (above ? hi_[k] : 0); }, seconds);
#pragma omp barrier
    // Items left at the boundary B = start of range b: stage k on [B − hi_k, B + lo_k).
#pragma omp for schedule(static)
    for (int b = 1; b < used; ++b) {
      const long B = range_begin(b);
      sweep(
          stages, hi_, B, B + lo_max + hi_max - 1, [&](std::size_t k) { return B - hi_[k]; },
          [&](std::size_t k) { return B + lo_[k]; }, seconds);
    }
  }
}

}  // namespace cermet::mca
