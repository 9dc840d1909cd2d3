// dodeca-mpi: `dodeca optimize` over MPI processes, for two methods.
//  - --method search as an island model: every rank runs the search's rounds with its own chains
//    (seed + rank); after each round the ranks exchange incumbents (MPI_Allreduce of the best merit
//    with its rank, then a broadcast of that rank's configuration), so every rank continues from
//    the best over all of them and they stop together.
//  - --method certify with shared work: the warm-start search runs as islands, then the ranks
//    split the branch and bound's two passes over the animals, share incumbent values while they
//    run and reduce bound, counters and best candidate at the end (certify_peers.hpp,
//    certify_peers_mpi.cpp), so that every rank ends with the same proof.
// Rank 0 prints and writes the result. Run: mpirun -np N dodeca-mpi optimize ...

#include <mpi.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "certify_peers_mpi.hpp"
#include "cli_common.hpp"
#include "command_registry.hpp"
#include "commands/optimize_hook.hpp"
#include "dodeca/optimize/malloc_tuning.hpp"
#include "dodeca/status.hpp"

namespace {

using dodeca::ExitCode;

int g_rank = 0;
int g_size = 1;
int g_thread_level = MPI_THREAD_SINGLE;  // what MPI_Init_thread provided
/// Set when certify's final reduction has given every rank the same result: a proven infeasibility
/// is then every rank's, and ends the run without an abort.
bool g_reduced = false;

/// Integers per module in the broadcast: lattice (3), rotor, spin.
constexpr int kIntsPerModule = 5;

/// The exchange after a round (search.hpp IslandExchange): the best merit over the ranks (ties to
/// the lowest rank, MPI_MAXLOC), that rank's configuration and time to best to everyone; stop if
/// any rank wants to.
bool exchange(dodeca::optimize::Incumbent& inc, bool stop) {
  struct {
    double merit;
    int rank;
  } mine{inc.found ? inc.merit : -std::numeric_limits<double>::infinity(), g_rank}, best{};
  MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, MPI_COMM_WORLD);
  int want = stop ? 1 : 0, any = 0;
  MPI_Allreduce(&want, &any, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  if (best.merit == -std::numeric_limits<double>::infinity()) return any != 0;  // nobody found one yet
  int n = g_rank == best.rank ? static_cast<int>(inc.best.size()) : 0;
  MPI_Bcast(&n, 1, MPI_INT, best.rank, MPI_COMM_WORLD);
  std::vector<int> buf(static_cast<std::size_t>(kIntsPerModule * n));
  double ttb = inc.time_to_best;
  if (g_rank == best.rank)
    for (int i = 0; i < n; ++i) {
      const auto& m = inc.best[static_cast<std::size_t>(i)];
      int* b = &buf[static_cast<std::size_t>(kIntsPerModule * i)];
      b[0] = m.lattice[0], b[1] = m.lattice[1], b[2] = m.lattice[2], b[3] = m.rotor;
      b[4] = m.spin == dodeca::Spin::kCW ? 0 : 1;
    }
  MPI_Bcast(buf.data(), kIntsPerModule * n, MPI_INT, best.rank, MPI_COMM_WORLD);
  MPI_Bcast(&ttb, 1, MPI_DOUBLE, best.rank, MPI_COMM_WORLD);
  if (g_rank != best.rank) {
    inc.best.clear();
    for (int i = 0; i < n; ++i) {
      const int* b = &buf[static_cast<std::size_t>(kIntsPerModule * i)];
      inc.best.push_back({{b[0], b[1], b[2]}, b[3], b[4] == 0 ? dodeca::Spin::kCW : dodeca::Spin::kCCW});
    }
    inc.found = true;
    inc.merit = best.merit;
    inc.time_to_best = ttb;
  }
  return any != 0;
}

/// A failure on one rank: say which, then end every rank (the others may wait in a collective).
[[noreturn]] void fail(ExitCode code, const std::string& kind, const std::string& what) {
  // One write of the whole line: mpirun forwards each rank's stderr as it comes, and a line written
  // in pieces would interleave with another rank's progress.
  const std::string line = "dodeca-mpi: rank " + std::to_string(g_rank) + " of " + std::to_string(g_size) + ": " +
                           kind + ": " + what + "\n";
  std::cerr << line << std::flush;
  if (g_size > 1) MPI_Abort(MPI_COMM_WORLD, static_cast<int>(code));
  MPI_Finalize();
  std::exit(static_cast<int>(code));
}

void install_hook() {
  auto& hook = dodeca::cli::optimize_hook();
  hook.primary = g_rank == 0;
  hook.start_path = [](const std::string& p) {
    // "{rank}" in --start: one start file per island.
    std::string s = p;
    for (auto at = s.find("{rank}"); at != std::string::npos; at = s.find("{rank}"))
      s.replace(at, 6, std::to_string(g_rank));
    return s;
  };
  hook.prepare = [](dodeca::api::OptimizeRequest& q) {
    q.island = g_rank;
    if (g_size > 1) q.exchange = exchange;  // certify: its warm-start search
    if (q.method == "certify") {
      // certify's worker threads call the peers one at a time, but from different threads.
      if (q.threads > 1 && g_size > 1 && g_thread_level < MPI_THREAD_SERIALIZED)
        throw dodeca::InputError("--threads " + std::to_string(q.threads) +
                                 ": certify over ranks with more than one thread needs MPI_THREAD_SERIALIZED, "
                                 "which this MPI library does not provide; use --threads 1");
      q.certify_peers = std::make_shared<dodeca::mpi::CertifyPeersMpi>(&g_reduced);
    }
  };
  hook.finish = [](dodeca::api::OptimizeReport& r) {
    r.extra["ranks"] = g_size;
    if (r.request.method == "certify") return;  // run_certify wrote nodes_all_ranks and the per-rank counts
    long long mine = r.extra.value("evaluations", 0LL), all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    r.extra["evaluations_all_ranks"] = all;
  };
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &g_thread_level);
  // The solvers free and re-allocate workspaces at a high rate; keep those pages mapped.
  (void)dodeca::optimize::tune_allocator_for_solvers();
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  CLI::App app{
      "dodeca-mpi: `dodeca optimize` on MPI processes. --method search runs as islands: each rank runs its own "
      "chains (seed + rank), incumbents are exchanged after every round (--rounds of --iterations, or until "
      "--time-limit), the result is the best over all ranks. --method certify shares the branch and bound: the "
      "ranks split its animals, share incumbent values as they go and reduce the bound, the counters (nodes: the "
      "sum over the ranks) and the best candidate at the end (no --checkpoint/--resume over more than one rank). "
      "Rank 0 prints the result and writes -o. `{rank}` in --start is replaced by the rank. Run with "
      "mpirun -np N (one rank per core, --threads 1)."};
  app.require_subcommand(1);
  ExitCode code = ExitCode::kOk;
  for (const auto& entry : dodeca::cli::command_registry())
    if (entry.name == "optimize") entry.setup(app, &code);
  install_hook();
  dodeca::cli::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Parse errors are the same on every rank: rank 0 reports, all end normally.
    const int rc = g_rank == 0 ? app.exit(e) : e.get_exit_code();
    MPI_Finalize();
    return rc == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  } catch (const dodeca::InputError& e) {
    fail(ExitCode::kBadInput, "error", e.what());
  } catch (const dodeca::InfeasibleError& e) {
    if (!g_reduced) fail(ExitCode::kInfeasible, "infeasible", e.what());
    if (g_rank == 0) std::cerr << "dodeca-mpi: infeasible: " << e.what() << "\n";
    MPI_Finalize();
    return static_cast<int>(ExitCode::kInfeasible);
  } catch (const dodeca::SolverError& e) {
    fail(ExitCode::kSolverFailure, "solver failure", e.what());
  } catch (const std::exception& e) {
    fail(ExitCode::kSolverFailure, "internal error", e.what());
  }
  MPI_Finalize();
  return static_cast<int>(code);
}
