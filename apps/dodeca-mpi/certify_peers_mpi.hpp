#pragma once
// The ranks of MPI_COMM_WORLD sharing one certified branch and bound (certify_peers.hpp).

#include <mpi.h>

#include <array>
#include <deque>
#include <vector>

#include "dodeca/optimize/certify_peers.hpp"

namespace dodeca::mpi {

/// Collectives on a duplicate of MPI_COMM_WORLD (kept apart from the island search's), the news by
/// MPI_Isend / MPI_Iprobe. certify never makes two calls at once; with worker threads they come
/// from several threads, which needs MPI_THREAD_SERIALIZED (checked by the caller).
class CertifyPeersMpi final : public optimize::CertifyPeers {
 public:
  /// `reduced` (if given) is set once every rank has entered the final reduction (max_loc): from
  /// then on the ranks' results are the same, so is an outcome that follows from them.
  explicit CertifyPeersMpi(bool* reduced = nullptr);
  ~CertifyPeersMpi() override;
  CertifyPeersMpi(const CertifyPeersMpi&) = delete;
  CertifyPeersMpi& operator=(const CertifyPeersMpi&) = delete;

  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }
  void max_all(std::vector<double>& v) override;
  void sum_all(std::vector<long long>& v) override;
  [[nodiscard]] std::pair<double, int> max_loc(double value) override;
  void broadcast(std::vector<ModuleSpec>& modules, double& seconds, int root) override;
  void post(const optimize::CertifyNews& news) override;
  void poll(std::vector<optimize::CertifyNews>& latest) override;
  void end_news(std::vector<optimize::CertifyNews>& latest) override;

 private:
  /// One news as sent: incumbent, open bound, finished, nodes (counts exact below 2⁵³).
  using Packet = std::array<double, 4>;
  struct Sending {
    Packet data;
    MPI_Request request;
  };
  void receive(int source, std::vector<optimize::CertifyNews>& latest);
  void complete_sends(bool wait);

  MPI_Comm comm_ = MPI_COMM_NULL;
  bool* reduced_ = nullptr;
  int rank_ = 0, size_ = 1;
  std::deque<Sending> sending_;       // deque: the buffers stay where MPI_Isend was given them
  std::vector<long long> sent_, received_;  // news per rank
};

}  // namespace dodeca::mpi
