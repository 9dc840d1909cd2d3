// The certified branch and bound shared by ranks (certify_peers.hpp), without MPI: an in-process
// CertifyPeers whose "ranks" are threads. Two ranks prove the one-process optimum and return the
// same result, each doing part of the work; a stop on one rank stops all with a bound that holds;
// a proof of infeasibility is every rank's; checkpoints are refused over ranks.

#include <gtest/gtest.h>

#include <atomic>
#include <barrier>
#include <deque>
#include <mutex>
#include <thread>

#include "dodeca/optimize/certify.hpp"
#include "dodeca/optimize/certify_peers.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/status.hpp"
#include "certify_cases.hpp"

namespace dodeca::optimize {
namespace {

constexpr double kSameOptimum = 1e-8;

/// What the ranks share: one slot per rank for each collective, a barrier before and after reading
/// (so that no rank overwrites a slot another still reads), and one mailbox per rank for the news.
struct Hub {
  explicit Hub(int n)
      : size(n), sync(n), doubles(static_cast<std::size_t>(n)), longs(static_cast<std::size_t>(n)),
        values(static_cast<std::size_t>(n)), modules(static_cast<std::size_t>(n)), seconds(static_cast<std::size_t>(n)),
        mail(static_cast<std::size_t>(n)) {}
  int size;
  std::barrier<> sync;
  std::vector<std::vector<double>> doubles;
  std::vector<std::vector<long long>> longs;
  std::vector<double> values;
  std::vector<std::vector<ModuleSpec>> modules;
  std::vector<double> seconds;
  std::mutex mail_mutex;
  std::vector<std::deque<std::pair<int, CertifyNews>>> mail;  // per receiver: (sender, news)
  std::atomic<long long> posts{0};
};

class ThreadPeers final : public CertifyPeers {
 public:
  ThreadPeers(Hub& hub, int rank) : h_(hub), r_(rank) {}
  [[nodiscard]] int rank() const override { return r_; }
  [[nodiscard]] int size() const override { return h_.size; }
  void max_all(std::vector<double>& v) override {
    h_.doubles[me()] = v;
    h_.sync.arrive_and_wait();
    for (const auto& s : h_.doubles)
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::max(v[i], s[i]);
    h_.sync.arrive_and_wait();
  }
  void sum_all(std::vector<long long>& v) override {
    h_.longs[me()] = v;
    h_.sync.arrive_and_wait();
    std::fill(v.begin(), v.end(), 0);
    for (const auto& s : h_.longs)
      for (std::size_t i = 0; i < v.size(); ++i) v[i] += s[i];
    h_.sync.arrive_and_wait();
  }
  std::pair<double, int> max_loc(double value) override {
    h_.values[me()] = value;
    h_.sync.arrive_and_wait();
    std::pair<double, int> best{h_.values[0], 0};
    for (int r = 1; r < h_.size; ++r)
      if (h_.values[static_cast<std::size_t>(r)] > best.first) best = {h_.values[static_cast<std::size_t>(r)], r};
    h_.sync.arrive_and_wait();
    return best;
  }
  void broadcast(std::vector<ModuleSpec>& modules, double& seconds, int root) override {
    if (r_ == root) {
      h_.modules[me()] = modules;
      h_.seconds[me()] = seconds;
    }
    h_.sync.arrive_and_wait();
    modules = h_.modules[static_cast<std::size_t>(root)];
    seconds = h_.seconds[static_cast<std::size_t>(root)];
    h_.sync.arrive_and_wait();
  }
  void post(const CertifyNews& news) override {
    const std::lock_guard<std::mutex> lock(h_.mail_mutex);
    for (int r = 0; r < h_.size; ++r)
      if (r != r_) h_.mail[static_cast<std::size_t>(r)].emplace_back(r_, news);
    ++h_.posts;
  }
  void poll(std::vector<CertifyNews>& latest) override {
    const std::lock_guard<std::mutex> lock(h_.mail_mutex);
    auto& box = h_.mail[me()];
    for (; !box.empty(); box.pop_front()) latest[static_cast<std::size_t>(box.front().first)] = box.front().second;
  }
  void end_news(std::vector<CertifyNews>& latest) override {
    h_.sync.arrive_and_wait();  // every rank has stopped posting
    poll(latest);
    h_.sync.arrive_and_wait();
  }

 private:
  [[nodiscard]] std::size_t me() const { return static_cast<std::size_t>(r_); }
  Hub& h_;
  int r_;
};

/// certify on `ranks` threads, each with options made by `options_of(rank)` and its own peers.
template <class F>
std::vector<CertifyResult> certify_on_ranks(int ranks, F options_of, Hub& hub) {
  std::vector<CertifyResult> out(static_cast<std::size_t>(ranks));
  std::vector<std::thread> pool;
  for (int r = 0; r < ranks; ++r)
    pool.emplace_back([&, r] {
      CertifyOptions o = options_of(r);
      o.peers = std::make_shared<ThreadPeers>(hub, r);
      out[static_cast<std::size_t>(r)] = certify(o);
    });
  for (auto& t : pool) t.join();
  return out;
}

using test_cases::four_modules_4dof;

TEST(CertifyPeers, TwoRanksProveTheOneProcessOptimumAndShareTheWork) {
  for (int threads : {1, 2}) {
    CertifyOptions o = four_modules_4dof();
    o.threads = threads;
    const CertifyResult alone = certify(o);
    ASSERT_EQ(alone.status, SolveStatus::kOptimal) << alone.message;
    EXPECT_EQ(alone.ranks, 1);
    ASSERT_EQ(alone.nodes_per_rank.size(), 1U);
    EXPECT_EQ(alone.nodes_per_rank[0], alone.nodes);
    Hub hub(2);
    const auto rs = certify_on_ranks(2, [&](int) { return o; }, hub);
    for (const CertifyResult& r : rs) {
      ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
      EXPECT_NEAR(r.score.value, alone.score.value, kSameOptimum * alone.score.value) << threads;
      EXPECT_GE(r.bound, r.score.value);
      EXPECT_LE(r.gap, kCertifyRelativeGap);
      EXPECT_EQ(r.ranks, 2);
      EXPECT_EQ(r.animals, alone.animals);
      ASSERT_EQ(r.nodes_per_rank.size(), 2U);
      EXPECT_EQ(r.nodes, r.nodes_per_rank[0] + r.nodes_per_rank[1]);
      for (long long explored : r.animals_explored_per_rank) EXPECT_GT(explored, 0) << threads;
      for (long long nodes : r.nodes_per_rank) EXPECT_GT(nodes, 0) << threads;
    }
    // Every rank returns the same result: the best candidate, bound and sums.
    EXPECT_EQ(rs[0].best, rs[1].best);
    EXPECT_EQ(rs[0].score.value, rs[1].score.value);
    EXPECT_EQ(rs[0].bound, rs[1].bound);
    EXPECT_EQ(rs[0].nodes, rs[1].nodes);
    EXPECT_EQ(rs[0].leaves, rs[1].leaves);
    EXPECT_EQ(rs[0].animals_pruned, rs[1].animals_pruned);
    EXPECT_GT(hub.posts.load(), 0);  // incumbent values went to the other rank
  }
}

TEST(CertifyPeers, ThreeRanksAndAStartOnOneRankOnly) {
  // The start reaches the other ranks as an incumbent value; the optimum is the same.
  const CertifyResult alone = certify(four_modules_4dof());
  ASSERT_EQ(alone.status, SolveStatus::kOptimal);
  Hub hub(3);
  const auto rs = certify_on_ranks(
      3,
      [&](int r) {
        CertifyOptions o = four_modules_4dof();
        if (r == 2) o.start = alone.best;
        return o;
      },
      hub);
  for (const CertifyResult& r : rs) {
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
    EXPECT_NEAR(r.score.value, alone.score.value, kSameOptimum * alone.score.value);
    EXPECT_EQ(r.best, rs[0].best);
  }
  EXPECT_TRUE(rs[2].start_used);
  // With the optimum known from the start, the ranks together cut at least as much as one alone.
  EXPECT_LE(rs[0].nodes, alone.nodes);
}

TEST(CertifyPeers, AStopOnOneRankStopsEveryRankWithABoundThatHolds) {
  const CertifyResult alone = certify(four_modules_4dof());
  ASSERT_EQ(alone.status, SolveStatus::kOptimal);
  Hub hub(2);
  const auto rs = certify_on_ranks(
      2,
      [](int r) {
        CertifyOptions o = four_modules_4dof();
        if (r == 1) o.time_limit = 1e-4;  // stops in the first pass
        return o;
      },
      hub);
  for (const CertifyResult& r : rs) {
    EXPECT_EQ(r.status, SolveStatus::kLimit) << r.message;
    EXPECT_GE(r.bound, alone.score.value * (1.0 - kSameOptimum));
    EXPECT_TRUE(r.bound_over_all_animals);
  }
  EXPECT_EQ(rs[0].bound, rs[1].bound);
}

TEST(CertifyPeers, InfeasibilityIsProvenOnEveryRank) {
  // As Certify.ProvesInfeasibility: 4 modules have rank <= 4, no 5DOF candidate exists.
  int tilted = -1;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1 && tilted < 0) tilted = d.index;
  Hub hub(2);
  const auto rs = certify_on_ranks(
      2,
      [&](int) {
        CertifyOptions o = four_modules_4dof();
        o.constraints.dof = 5;
        o.constraints.allowed_rotors = {geometry::up_direction(), tilted};
        return o;
      },
      hub);
  for (const CertifyResult& r : rs) {
    EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
    EXPECT_FALSE(r.found);
  }
}

TEST(CertifyPeers, CheckpointsAreRefusedOverRanks) {
  Hub hub(2);
  CertifyOptions o = four_modules_4dof();
  o.peers = std::make_shared<ThreadPeers>(hub, 0);
  o.checkpoint = "unused.json";
  EXPECT_EQ(o.validate(), "checkpoint: not supported over more than one rank");
  o.checkpoint.clear();
  o.resume = CertifyCheckpoint{};
  EXPECT_EQ(o.validate(), "resume: not supported over more than one rank");
  // One rank is a process alone: a checkpoint is fine.
  Hub one(1);
  o.peers = std::make_shared<ThreadPeers>(one, 0);
  o.resume.reset();
  o.checkpoint = "unused.json";
  EXPECT_EQ(o.validate(), "");
}

}  // namespace
}  // namespace dodeca::optimize
