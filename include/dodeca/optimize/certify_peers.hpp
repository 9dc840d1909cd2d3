#pragma once
/// @file The processes ("ranks") that share one certified branch and bound (certify.hpp), as the
/// branch and bound sees them: an abstract interface, so that the library needs no message-passing
/// library (dodeca-mpi implements it with MPI).
///
/// How certify shares the work over `size()` ranks, each running certify with the same options:
///  - pass 1: rank r bounds the animals k with k % size == r (in the deterministic order of
///    lattice_animals); `max_all` then gives every rank every animal's root bound and infeasible
///    flag, and every rank sorts the same list the same way (ties by that order);
///  - pass 2: rank r explores the animals j of the sorted list with j % size == r (its threads take
///    them in order). While running it `post`s its incumbent value whenever it improves, and its
///    progress once a second, and `poll`s the others' news every few hundred nodes: a received
///    incumbent value only raises the pruning threshold (some rank has scored a candidate of that
///    value and holds it), so every pruned bound stays a proof;
///  - the end: `end_news`, then one reduction: the bound is the maximum over the ranks (each covers
///    its own animals), the counters are summed, the best candidate is `broadcast` from the rank
///    with the best value (`max_loc`), and the status is combined (any rank interrupted:
///    interrupted; any at its limit: limit; otherwise optimal or infeasible from the combined
///    values). Every rank returns the same result.
///
/// Calls. certify makes no two calls at once (one mutex), but they may come from any of its worker
/// threads (an implementation over MPI needs MPI_THREAD_SERIALIZED when threads > 1). The collective
/// calls (max_all, sum_all, max_loc, broadcast, end_news) come from the thread that called certify,
/// in the same order on every rank; a rank that fails must end the others (it may be waiting in one).

#include <limits>
#include <utility>
#include <vector>

#include "dodeca/config/configuration.hpp"

namespace dodeca::optimize {

/// What a rank tells the others while it explores (sent without waiting).
struct CertifyNews {
  double incumbent = -std::numeric_limits<double>::infinity();  ///< best value it knows (−∞: none)
  /// Bound of its animals not finished yet (the first one's root bound): progress only, and since it
  /// only decreases, an old one is still a bound.
  double open_bound = std::numeric_limits<double>::infinity();
  long long finished = 0;  ///< its animals finished
  long long nodes = 0;     ///< its nodes so far
};

class CertifyPeers {
 public:
  virtual ~CertifyPeers() = default;
  [[nodiscard]] virtual int rank() const = 0;  ///< 0 .. size − 1
  [[nodiscard]] virtual int size() const = 0;  ///< ranks sharing the run (1: alone)

  /// Collective: v becomes the elementwise maximum over the ranks (every rank passes the same size).
  virtual void max_all(std::vector<double>& v) = 0;
  /// Collective: v becomes the elementwise sum over the ranks.
  virtual void sum_all(std::vector<long long>& v) = 0;
  /// Collective: the largest value over the ranks and the lowest rank that has it.
  [[nodiscard]] virtual std::pair<double, int> max_loc(double value) = 0;
  /// Collective: `root`'s modules and seconds replace every other rank's.
  virtual void broadcast(std::vector<ModuleSpec>& modules, double& seconds, int root) = 0;

  /// To every other rank, without waiting for it.
  virtual void post(const CertifyNews& news) = 0;
  /// Without waiting: latest[r] becomes the last news received from rank r, when one came
  /// (latest has size() entries; other entries are left as they are).
  virtual void poll(std::vector<CertifyNews>& latest) = 0;
  /// Collective, once every rank has stopped posting: receives every news still on its way (into
  /// latest, as poll) and completes this rank's sends.
  virtual void end_news(std::vector<CertifyNews>& latest) = 0;
};

}  // namespace dodeca::optimize
