// How the engine shares a loop among threads so that the results do not depend on the sharing.
//
// Every parallel loop of a step either writes each body from one iteration only (integration,
// drag) or sums the contributions to a body in an order fixed by the data, not by the threads
// (contacts: see PairContactEffect). Any split of such a loop gives bit-identical results, so
// the split may follow the measured time: TimedSplit moves the boundaries between the threads'
// shares of a range until each thread spends the same time on its share. Contact work is far
// from uniform (a pair in contact costs several times one that is only listed, and a settling
// bed has its contacts at the bottom, its listed-only pairs above), so a split by count alone
// leaves one thread waiting for the other (docs/performance.md, "Threads").
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace recoat::sim {

// Boundaries 0 = f_0 <= f_1 <= ... <= f_T = 1 between T threads' shares of a range of work,
// as fractions of it, adjusted from the time each thread spent on its share.
class TimedSplit {
 public:
  // T equal shares if the thread count changed; otherwise keeps the learnt boundaries.
  void set_threads(int threads) {
    if (int(f_.size()) == threads + 1) return;
    f_.resize(threads + 1);
    for (int t = 0; t <= threads; ++t) f_[t] = double(t) / threads;
    seconds_.assign(threads, 0.0);
    actual_.assign(f_.begin(), f_.end());
  }
  int threads() const { return int(f_.size()) - 1; }
  // Where thread t's share should begin, as a fraction of the range.
  double boundary(int t) const { return f_[t]; }
  // The same as an index into a range of n items (t = threads() gives n).
  std::size_t begin_of(int t, std::size_t n) const {
    return t >= threads() ? n : std::min(n, std::size_t(f_[t] * double(n)));
  }
  // Thread t's share as it was actually used (boundaries are rounded to whole bodies), and the
  // seconds it took; call from each thread, then rebalance() once all have.
  void record(int t, double begin_fraction, double seconds) {
    actual_[t] = begin_fraction;
    seconds_[t] = seconds;
  }
  // Moves each boundary half way to where the times would have been equal, taking the work
  // as uniform within each share (the half step damps the noise of single measurements).
  void rebalance() {
    const int T = threads();
    if (T < 2) return;
    actual_[0] = 0;
    actual_[T] = 1;
    double total = 0;
    for (int t = 0; t < T; ++t) total += seconds_[t];
    if (!(total > 0)) return;
    std::vector<double>& target = scratch_;
    target.assign(T + 1, 0.0);
    target[T] = 1;
    // Walk the piecewise-linear cumulative time C(x) to the points C = total t/T.
    int s = 0;
    double c0 = 0;  // C at actual_[s]
    for (int t = 1; t < T; ++t) {
      const double want = total * t / T;
      while (s < T - 1 && c0 + seconds_[s] < want) c0 += seconds_[s++];
      const double width = actual_[s + 1] - actual_[s];
      const double u = seconds_[s] > 0 ? std::clamp((want - c0) / seconds_[s], 0.0, 1.0) : 0.5;
      target[t] = actual_[s] + u * width;
    }
    for (int t = 1; t < T; ++t) f_[t] = f_[t] + 0.5 * (target[t] - f_[t]);
    for (int t = 1; t <= T; ++t) f_[t] = std::clamp(f_[t], f_[t - 1], 1.0);
  }

 private:
  std::vector<double> f_{0.0, 1.0}, seconds_{0.0}, actual_{0.0, 1.0}, scratch_;
};

}  // namespace recoat::sim
