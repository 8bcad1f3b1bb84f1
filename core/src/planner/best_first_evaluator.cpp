#include <algorithm>

#include "cycle_context.hpp"

namespace omnidwa::planner_detail {

namespace {
constexpr std::size_t kFirstBatch = 8;   // the size of pass 2's first batch
constexpr std::uint32_t kSortKept = 64;  // survivor lists up to this long are sorted
// Best-first evaluates few rollouts in full: the C_path grid (same costs bit for bit) is built
// only once that count passes kPathGridAfter, where it starts to pay for its build.
constexpr std::size_t kPathGridAfter = 256;
// The finer O_u bounds (PlannerConfig::unknown_fine_bound_groups) likewise, after this many.
constexpr std::size_t kFineBoundsAfter = 64;
}  // namespace

void BestFirstEvaluator::resize(std::size_t n) {
  lower_.resize(n);
  ends_.resize(n);
  top_.resize(chunk_count(n) * kFirstBatch);
  top_count_.resize(chunk_count(n));
  sorted_.resize(chunk_count(n));
  taken_.resize(n, 0);
  heap_.reserve(n);
  full_.reserve(n);
  batch_.reserve(n);
}

// One run's running state: the best so far, the samples decided and evaluated in full.
struct BestFirstEvaluator::Run {
  BestFirstEvaluator& b;
  CycleContext& c;
  SampleBuffers& s;
  LowerBoundContext lbc;
  Evaluation e;
  std::size_t decided = 0;
  std::size_t full = 0;  // samples of pass 2 so far
  double seed = CycleContext::kInf;

  Run(BestFirstEvaluator& b_, CycleContext& c_) : b(b_), c(c_), s(c_.s) {
    e.best = c.n;
    for (int t = 0; t < kCostTermCount; ++t) lbc.w[t] = c.w[t];
    lbc.p_goal_W = c.cost.p_goal_W;
    lbc.q_goal_W = c.cost.q_goal_W;
    lbc.p_look_W = c.cost.p_look_W;
    lbc.camera_axis_B = c.cost.camera_axis_B;
    lbc.unknown = c.unknown_bounds;
  }
  bool smaller(std::uint32_t a, std::uint32_t d) const {
    const double* L = b.lower_.data();
    return L[a] < L[d] || (L[a] == L[d] && a < d);
  }
  // Pass 1 kept the end pose in ends only (contiguous); the rollout slot K-1 gets it now.
  void finish_one(std::uint32_t i, double bound) {
    const std::size_t k = s.rollouts.index(i, c.K - 1);
    s.rollouts.px[k] = b.ends_.px[i], s.rollouts.py[k] = b.ends_.py[i], s.rollouts.pz[k] = b.ends_.pz[i];
    s.rollouts.qw[k] = b.ends_.qw[i], s.rollouts.qx[k] = b.ends_.qx[i], s.rollouts.qy[k] = b.ends_.qy[i];
    s.rollouts.qz[k] = b.ends_.qz[i];
    bool was_pruned;
    c.eval_one_pruned(i, bound, was_pruned);
    s.pruned[i] = was_pruned;
  }
  void tally(std::uint32_t i) {
    e.counts.pruned += s.pruned[i];
    e.counts.rejected_static += s.hit_static[i] >= 0;
    e.counts.rejected_unknown += s.hit_unknown[i] >= 0;
    e.counts.rejected_tilt += s.constraint[i] == kTiltEnvelope;
    e.counts.rejected_unobserved += s.constraint[i] == kBrakingRule;
    if (s.total[i] < e.best_J || (s.total[i] == e.best_J && s.total[i] < CycleContext::kInf && i < e.best))
      e.best_J = s.total[i], e.best = i;
    ++decided;
    b.full_.push_back(i);
  }
  void pass1_chunk(std::size_t ch);
  std::size_t pass1();
  void run_batch(const std::vector<std::uint32_t>& batch);
  void pass2(std::size_t done_chunks, std::size_t n_bound);
};

// Pass 1 for chunk ch: the end poses and lower bounds L of J (vectorised over the chunk); the
// samples whose L is within the seed bound are kept, and the chunk's kFirstBatch smallest
// (L, index) noted. A short survivor list is sorted whole, so the filter after the first batch
// can stop at its first sample beyond the bound.
void BestFirstEvaluator::Run::pass1_chunk(std::size_t ch) {
  const std::size_t first = std::max<std::size_t>(ch * kChunk, 2), last = std::min(c.n, ch * kChunk + kChunk);
  c.sample_range(first, last);
  compute_end_poses(c.T0, s.twists, c.H, first, last, &b.ends_, nullptr);
  cost_lower_bounds(lbc, b.ends_, first, last, b.lower_.data());
  std::uint32_t kept = 0;
  for (std::size_t i = first; i < last; ++i)
    if (!c.beyond(b.lower_[i], seed)) s.feasible_idx[ch * kChunk + kept++] = static_cast<std::uint32_t>(i);
  s.feasible_count[ch] = kept;
  std::uint32_t* top = b.top_.data() + ch * kFirstBatch;
  std::uint32_t nt = 0;
  std::uint32_t* kept_begin = s.feasible_idx.data() + ch * kChunk;
  auto less = [this](std::uint32_t a, std::uint32_t d) { return smaller(a, d); };
  b.sorted_[ch] = kept <= kSortKept;
  if (b.sorted_[ch]) {
    std::sort(kept_begin, kept_begin + kept, less);
    nt = std::min<std::uint32_t>(kept, kFirstBatch);
    std::copy(kept_begin, kept_begin + nt, top);
  } else {
    for (std::uint32_t j = 0; j < kept; ++j) {
      const std::uint32_t i = kept_begin[j];
      if (nt == kFirstBatch && !smaller(i, top[nt - 1])) continue;
      std::uint32_t k = nt < kFirstBatch ? nt++ : nt - 1;
      for (; k > 0 && smaller(i, top[k - 1]); --k) top[k] = top[k - 1];
      top[k] = i;
    }
  }
  b.top_count_[ch] = nt;
}

// Pass 1: slots 0 and 1 (current and previous-best commands) are evaluated in full first; their
// best J is the seed bound, and a sample whose L exceeds it is pruned at once (pass 2's bound
// is at most the seed). Returns the chunks done.
std::size_t BestFirstEvaluator::Run::pass1() {
  const std::size_t n0 = std::min<std::size_t>(2, c.n);
  compute_end_poses(c.T0, s.twists, c.H, 0, n0, &b.ends_, nullptr);
  for (std::uint32_t i = 0; i < n0; ++i) {
    finish_one(i, CycleContext::kInf);
    tally(i);
  }
  seed = e.best_J;
  auto chunks = [&](std::size_t b0, std::size_t b1) {
    for (std::size_t ch = b0; ch != b1; ++ch) pass1_chunk(ch);
  };
  return c.run_chunks(0, chunks);
}

void BestFirstEvaluator::Run::run_batch(const std::vector<std::uint32_t>& batch) {
  full += batch.size();
  if (full > kPathGridAfter) c.build_path_grid();
  if (full > kFineBoundsAfter) c.build_fine_bounds();
  const double bound = e.best_J;
  if (c.config.threads > 1 && batch.size() >= 4 * kFirstBatch) {
    auto some = [&](std::size_t j0, std::size_t j1) {
      for (std::size_t j = j0; j != j1; ++j) finish_one(batch[j], bound);
    };
    c.arena.parallel_for(0, batch.size(), 4, some);
  } else {
    for (const std::uint32_t i : batch) finish_one(i, bound);
  }
  for (const std::uint32_t i : batch) tally(i);
}

// Pass 2: batches of 8, 16, ... 512 survivors with the smallest (L, index), each sample
// evaluated in full against the best J of the earlier batches. The first batch comes from the
// chunks' own smallest 8 (the 8 smallest overall are among them); the rest from a min-heap of
// the survivors still within the bound after it.
void BestFirstEvaluator::Run::pass2(std::size_t done_chunks, std::size_t n_bound) {
  const double* L = b.lower_.data();
  auto less = [this](std::uint32_t a, std::uint32_t d) { return smaller(a, d); };
  std::size_t survivors = 0;
  auto& batch = b.batch_;
  batch.clear();
  for (std::size_t ch = 0; ch < done_chunks; ++ch) {
    survivors += s.feasible_count[ch];
    batch.insert(batch.end(), b.top_.begin() + static_cast<std::ptrdiff_t>(ch * kFirstBatch),
                 b.top_.begin() + static_cast<std::ptrdiff_t>(ch * kFirstBatch + b.top_count_[ch]));
  }
  const std::size_t pass1_pruned = (n_bound > 2 ? n_bound - 2 : 0) - survivors;
  e.counts.pruned += pass1_pruned;
  decided += pass1_pruned;
  const std::size_t first_batch = std::min(kFirstBatch, batch.size());
  std::partial_sort(batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(first_batch), batch.end(), less);
  batch.resize(first_batch);
  run_batch(batch);
  for (const std::uint32_t i : batch) b.taken_[i] = 1;
  auto& heap = b.heap_;
  heap.clear();
  std::size_t late_pruned = 0;
  for (std::size_t ch = 0; ch < done_chunks; ++ch)
    for (std::uint32_t j = 0; j < s.feasible_count[ch]; ++j) {
      const std::uint32_t i = s.feasible_idx[ch * kChunk + j];
      if (b.taken_[i]) b.taken_[i] = 0;
      else if (!c.beyond(L[i], e.best_J)) heap.push_back(i);
      else if (b.sorted_[ch]) {
        // Sorted: every later sample of the chunk is beyond too (none of them is taken: the
        // taken ones are the chunk's first, at most kFirstBatch, and precede any beyond one).
        late_pruned += s.feasible_count[ch] - j;
        break;
      } else ++late_pruned;
    }
  e.counts.pruned += late_pruned;
  decided += late_pruned;
  auto after = [this](std::uint32_t a, std::uint32_t d) { return smaller(d, a); };
  std::make_heap(heap.begin(), heap.end(), after);
  std::size_t batch_size = 2 * kFirstBatch;
  bool stopped = false;
  while (!heap.empty()) {
    if (c.past_deadline()) {  // the first batch always runs, as pass 1 does one chunk
      stopped = true;
      e.deadline_hit = true;
      break;
    }
    batch.clear();
    while (!heap.empty() && batch.size() < batch_size && !c.beyond(L[heap.front()], e.best_J)) {
      std::pop_heap(heap.begin(), heap.end(), after);
      batch.push_back(heap.back());
      heap.pop_back();
    }
    if (batch.empty()) break;  // the smallest remaining L exceeds the best J: all pruned
    run_batch(batch);
    batch_size = std::min<std::size_t>(2 * batch_size, 512);
  }
  // Samples left in the heap: pruned (their L exceeds best J), or undecided at a deadline.
  // No per-sample array is written for pruned samples: those arrays are only read when every
  // rollout is recorded, which turns pruning off.
  if (!stopped) {
    e.counts.pruned += heap.size();
    decided += heap.size();
  }
}

// Best-first (PlannerConfig::best_first): pass 1 bounds every sample from its end pose alone,
// pass 2 evaluates the most promising in full, in growing batches, until the smallest bound
// left exceeds the best J.
Evaluation BestFirstEvaluator::run(CycleContext& c) {
  full_.clear();
  Run r(*this, c);
  const std::size_t done_chunks = r.pass1();
  const std::size_t n_bound = std::min(c.n, done_chunks * kChunk);
  r.e.deadline_hit = n_bound < c.n;
  r.pass2(done_chunks, n_bound);
  r.e.counts.evaluated = r.decided;
  r.e.counts.feasible = r.decided - r.e.counts.rejected_static - r.e.counts.rejected_unknown -
                       r.e.counts.rejected_tilt - r.e.counts.rejected_unobserved - r.e.counts.pruned;
  return r.e;
}

}  // namespace omnidwa::planner_detail
