#include "certify_peers_mpi.hpp"

#include <chrono>
#include <thread>

namespace dodeca::mpi {
namespace {

constexpr int kNewsTag = 1;
/// Integers per module in the broadcast: lattice (3), rotor, spin.
constexpr int kIntsPerModule = 5;
/// While a rank waits for the others to finish their shares it sleeps this long between two
/// looks: a blocking collective would spin on a core another rank may need (oversubscribed runs).
constexpr auto kIdleLook = std::chrono::milliseconds(2);

}  // namespace

CertifyPeersMpi::CertifyPeersMpi(bool* reduced) : reduced_(reduced) {
  MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  sent_.assign(static_cast<std::size_t>(size_), 0);
  received_.assign(static_cast<std::size_t>(size_), 0);
}

CertifyPeersMpi::~CertifyPeersMpi() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  complete_sends(true);
  MPI_Comm_free(&comm_);
}

void CertifyPeersMpi::max_all(std::vector<double>& v) {
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_MAX, comm_);
}

void CertifyPeersMpi::sum_all(std::vector<long long>& v) {
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_LONG_LONG, MPI_SUM, comm_);
}

std::pair<double, int> CertifyPeersMpi::max_loc(double value) {
  struct {
    double value;
    int rank;
  } mine{value, rank_}, best{};
  MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm_);
  if (reduced_) *reduced_ = true;
  return {best.value, best.rank};
}

void CertifyPeersMpi::broadcast(std::vector<ModuleSpec>& modules, double& seconds, int root) {
  int n = rank_ == root ? static_cast<int>(modules.size()) : 0;
  MPI_Bcast(&n, 1, MPI_INT, root, comm_);
  std::vector<int> buf(static_cast<std::size_t>(kIntsPerModule * n));
  if (rank_ == root)
    for (int i = 0; i < n; ++i) {
      const ModuleSpec& m = modules[static_cast<std::size_t>(i)];
      int* b = &buf[static_cast<std::size_t>(kIntsPerModule * i)];
      b[0] = m.lattice[0], b[1] = m.lattice[1], b[2] = m.lattice[2], b[3] = m.rotor;
      b[4] = m.spin == Spin::kCW ? 0 : 1;
    }
  MPI_Bcast(buf.data(), kIntsPerModule * n, MPI_INT, root, comm_);
  MPI_Bcast(&seconds, 1, MPI_DOUBLE, root, comm_);
  if (rank_ == root) return;
  modules.clear();
  for (int i = 0; i < n; ++i) {
    const int* b = &buf[static_cast<std::size_t>(kIntsPerModule * i)];
    modules.push_back({{b[0], b[1], b[2]}, b[3], b[4] == 0 ? Spin::kCW : Spin::kCCW});
  }
}

void CertifyPeersMpi::post(const optimize::CertifyNews& news) {
  complete_sends(false);
  const Packet p{news.incumbent, news.open_bound, static_cast<double>(news.finished), static_cast<double>(news.nodes)};
  for (int r = 0; r < size_; ++r) {
    if (r == rank_) continue;
    sending_.push_back({p, MPI_REQUEST_NULL});
    Sending& s = sending_.back();
    MPI_Isend(s.data.data(), static_cast<int>(s.data.size()), MPI_DOUBLE, r, kNewsTag, comm_, &s.request);
    ++sent_[static_cast<std::size_t>(r)];
  }
}

void CertifyPeersMpi::receive(int source, std::vector<optimize::CertifyNews>& latest) {
  Packet p{};
  MPI_Recv(p.data(), static_cast<int>(p.size()), MPI_DOUBLE, source, kNewsTag, comm_, MPI_STATUS_IGNORE);
  ++received_[static_cast<std::size_t>(source)];
  // Messages from one rank arrive in the order sent (MPI's non-overtaking rule): this is its last.
  latest[static_cast<std::size_t>(source)] = {p[0], p[1], static_cast<long long>(p[2]), static_cast<long long>(p[3])};
}

void CertifyPeersMpi::poll(std::vector<optimize::CertifyNews>& latest) {
  complete_sends(false);
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kNewsTag, comm_, &flag, &status);
    if (!flag) return;
    receive(status.MPI_SOURCE, latest);
  }
}

void CertifyPeersMpi::end_news(std::vector<optimize::CertifyNews>& latest) {
  // Every rank has stopped posting once all are in the barrier; until then keep receiving.
  MPI_Request barrier = MPI_REQUEST_NULL;
  MPI_Ibarrier(comm_, &barrier);
  for (int done = 0;;) {
    MPI_Test(&barrier, &done, MPI_STATUS_IGNORE);
    if (done) break;
    poll(latest);
    std::this_thread::sleep_for(kIdleLook);
  }
  // Then each rank knows how many news every other one sent it, and takes the rest.
  std::vector<long long> expected(static_cast<std::size_t>(size_), 0);
  MPI_Alltoall(sent_.data(), 1, MPI_LONG_LONG, expected.data(), 1, MPI_LONG_LONG, comm_);
  for (int r = 0; r < size_; ++r)
    while (received_[static_cast<std::size_t>(r)] < expected[static_cast<std::size_t>(r)]) receive(r, latest);
  complete_sends(true);
}

void CertifyPeersMpi::complete_sends(bool wait) {
  while (!sending_.empty()) {
    int done = 0;
    if (wait) {
      MPI_Wait(&sending_.front().request, MPI_STATUS_IGNORE);
      done = 1;
    } else {
      MPI_Test(&sending_.front().request, &done, MPI_STATUS_IGNORE);
    }
    if (!done) return;
    sending_.pop_front();
  }
}

}  // namespace dodeca::mpi
