#pragma once
// A fused sweep over the automata: several stages of the time step run chunk by chunk in one
// pass, so that the state of a few chunks stays in cache from one stage to the next instead of
// every stage streaming the whole state from memory (docs/theory/kernel-layout.md: the separate
// passes were memory-bound at 40 000 automata).
//
// Automata are cut into chunks of whole lattice rows (consecutive ids); the pairs of chunk c are
// those whose first automaton i lies in it (pairs are stored row by row). A pair joins a row to
// itself or to the next, so a pair of chunk c touches automata of chunks c and c + 1 only, and an
// automaton of chunk c belongs to pairs of chunks c − 1 and c only. So
//   - a pair stage on chunk c needs the previous stage done on chunks c and c + 1;
//   - an automaton stage on chunk c needs the previous stage done on chunks c − 1 and c.
// Stage k on chunk c then runs at "time" T = c + hi_k, where hi_k counts the pair stages up to k,
// and the sweep is T = 0, 1, …: one item per stage per T.
//
// Threads own contiguous chunk ranges and run, in the same order, the items whose dependency
// cone lies inside their range; after a barrier, the items left at each boundary between two
// ranges run in the same order. Every item is the same call on the same chunk whatever the
// thread count, and the chunks do not depend on it, so results are bitwise identical on any
// number of threads.
#include <cstddef>
#include <vector>

namespace cermet::mca {

/// A non-owning reference to a callable `void(std::size_t chunk)`: a stage of the sweep.
class ChunkFn {
 public:
  template <class F>
  ChunkFn(const F& f)  // NOLINT(google-explicit-constructor): a view, like std::function_ref
      : object_(&f), call_([](const void* o, std::size_t c) { (*static_cast<const F*>(o))(c); }) {}
  void operator()(std::size_t chunk) const { call_(object_, chunk); }

 private:
  const void* object_;
  void (*call_)(const void*, std::size_t);
};

enum class StageKind { Automaton, Pair };

struct WavefrontStage {
  ChunkFn run;
  StageKind kind;
};

/// The sweep's stages, not owned: a view of a std::array or std::vector of them (the solver's
/// step builds its seven on the stack, without an allocation per step).
class StageList {
 public:
  template <class Container>
  StageList(const Container& c)  // NOLINT(google-explicit-constructor): a view, like std::span
      : data_(c.data()), size_(c.size()) {}
  std::size_t size() const { return size_; }
  const WavefrontStage& operator[](std::size_t k) const { return data_[k]; }

 private:
  const WavefrontStage* data_;
  std::size_t size_;
};

class Wavefront {
 public:
  /// The stages in step order; the first may be of either kind (it depends on nothing).
  explicit Wavefront(std::vector<StageKind> kinds);

  /// Runs every stage on every chunk of [0, chunks) once, each after what it needs, on up to
  /// `threads` threads. stage_seconds[t · stages + k] accumulates the time thread t spent in stage
  /// k (size ≥ threads · stages).
  void run(StageList stages, std::size_t chunks, int threads, double* stage_seconds) const;

  /// Threads that run() uses for this many chunks: ranges narrower than the dependency cone
  /// fall back to fewer threads.
  int threads_used(std::size_t chunks, int threads) const;

  std::size_t stage_count() const { return lo_.size(); }
  /// Chunks below (lo) and above (hi) chunk c whose earlier stages stage k depends on.
  int lo(std::size_t k) const { return lo_[k]; }
  int hi(std::size_t k) const { return hi_[k]; }

 private:
  std::vector<int> lo_, hi_;
};

}  // namespace cermet::mca
