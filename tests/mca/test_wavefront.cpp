// The fused sweep's scheduler (wavefront.hpp): every stage runs on every chunk exactly once, and
// only after the items it depends on have finished — on any thread count, including ranges that
// leave items at several boundaries. An item that ran early or twice would be a race in the solver
// that no physics test is sure to see.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "cermet/mca/wavefront.hpp"

using namespace cermet::mca;

namespace {

const std::vector<StageKind> kSolverStages{StageKind::Automaton, StageKind::Pair,
                                           StageKind::Automaton, StageKind::Pair,
                                           StageKind::Automaton, StageKind::Pair};

struct Trace {
  std::atomic<long> clock{0};
  std::vector<std::vector<long>> start, end, runs;
  Trace(std::size_t stages, std::size_t chunks)
      : start(stages, std::vector<long>(chunks, -1)),
        end(stages, std::vector<long>(chunks, -1)),
        runs(stages, std::vector<long>(chunks, 0)) {}
};

/// Runs the stages over `chunks` on `threads` and checks order and coverage.
void check_schedule(const std::vector<StageKind>& kinds, std::size_t chunks, int threads) {
  const Wavefront wf(kinds);
  Trace trace(kinds.size(), chunks);
  struct Recorder {
    Trace* t;
    std::size_t k;
    void operator()(std::size_t c) const {
      t->start[k][c] = t->clock.fetch_add(1);
      ++t->runs[k][c];
      t->end[k][c] = t->clock.fetch_add(1);
    }
  };
  std::vector<Recorder> recorders;
  for (std::size_t k = 0; k < kinds.size(); ++k) recorders.push_back({&trace, k});
  std::vector<WavefrontStage> stages;
  for (std::size_t k = 0; k < kinds.size(); ++k) stages.push_back({recorders[k], kinds[k]});
  std::vector<double> seconds(std::size_t(threads) * kinds.size(), 0.0);
  wf.run(stages, chunks, threads, seconds.data());
  for (std::size_t k = 0; k < kinds.size(); ++k)
    for (std::size_t c = 0; c < chunks; ++c) {
      ASSERT_EQ(trace.runs[k][c], 1)
          << "stage " << k << " chunk " << c << " of " << chunks << " on " << threads << " threads";
      if (k == 0) continue;
      // A pair stage needs the previous stage on c and c + 1, an automaton stage on c − 1 and c.
      const long lo = kinds[k] == StageKind::Pair ? long(c) : long(c) - 1;
      for (long d = lo; d <= lo + 1; ++d) {
        if (d < 0 || d >= long(chunks)) continue;
        EXPECT_LT(trace.end[k - 1][std::size_t(d)], trace.start[k][c])
            << "stage " << k << " chunk " << c << " ran before stage " << k - 1 << " chunk " << d
            << " finished (" << chunks << " chunks, " << threads << " threads)";
      }
    }
}

TEST(Wavefront, EveryItemOnceAndAfterItsDependencies) {
  for (std::size_t chunks : {1u, 2u, 7u, 8u, 9u, 16u, 23u, 40u, 97u})
    for (int threads : {1, 2, 3, 4}) check_schedule(kSolverStages, chunks, threads);
}

TEST(Wavefront, OtherStageSequences) {
  // Two pair stages in a row and a leading pair stage: the cone arithmetic is general.
  const std::vector<StageKind> pp{StageKind::Pair, StageKind::Pair, StageKind::Automaton,
                                  StageKind::Automaton, StageKind::Pair};
  for (std::size_t chunks : {5u, 30u, 64u})
    for (int threads : {1, 2, 3}) check_schedule(pp, chunks, threads);
}

TEST(Wavefront, ConeAndThreadFallback) {
  const Wavefront wf(kSolverStages);
  // lo counts automaton stages after the first, hi the pair stages.
  EXPECT_EQ(wf.lo(5), 2);
  EXPECT_EQ(wf.hi(5), 3);
  // Ranges need cone + 3 = 8 chunks: 15 chunks are one thread's, 16 two threads'.
  EXPECT_EQ(wf.threads_used(15, 2), 1);
  EXPECT_EQ(wf.threads_used(16, 2), 2);
  EXPECT_EQ(wf.threads_used(1000, 2), 2);
  EXPECT_EQ(wf.threads_used(24, 4), 3);
}

}  // namespace
