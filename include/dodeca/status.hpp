#pragma once
/// @file Error vocabulary and CLI exit codes (docs/cli.md). Header-only, like the other shared
/// vocabulary headers of include/dodeca/ (types.hpp, tolerances.hpp).
///
/// Bad caller input throws `InputError` (exit code 2). Expected numerical outcomes are results,
/// not exceptions: they carry a `SolveStatus`; the CLI maps `kInfeasible` to exit code 3 and
/// solver failures or limits to 4. `InfeasibleError` / `SolverError` exist for code paths where a
/// result object cannot be returned (e.g. a CLI verb that cannot proceed).

#include <stdexcept>
#include <string>
#include <utility>

namespace dodeca {

/// Process exit codes of the CLI contract (docs/cli.md).
/// kInterrupted (130 = 128 + SIGINT, the shell's convention) is a run stopped by Ctrl-C that wrote
/// what it had, marked partial.
enum class ExitCode : int { kOk = 0, kBadInput = 2, kInfeasible = 3, kSolverFailure = 4, kInterrupted = 130 };

/// Outcome of an optimisation or numerical procedure.
/// kInterrupted: stopped on request (a CancelToken); the result holds the best found so far.
enum class SolveStatus { kOptimal, kFeasible, kInfeasible, kLimit, kFailure, kInterrupted };

/// Lower-case name of a status ("optimal", "feasible", "infeasible", "limit", "failure",
/// "interrupted").
[[nodiscard]] constexpr const char* to_string(SolveStatus s) noexcept {
  switch (s) {
    case SolveStatus::kOptimal: return "optimal";
    case SolveStatus::kFeasible: return "feasible";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kLimit: return "limit";
    case SolveStatus::kFailure: return "failure";
    case SolveStatus::kInterrupted: return "interrupted";
  }
  return "failure";
}

/// The CLI exit code of a status: 0 for optimal/feasible, 3 infeasible, 4 limit/failure, 130
/// interrupted.
[[nodiscard]] constexpr ExitCode exit_code_for(SolveStatus s) noexcept {
  switch (s) {
    case SolveStatus::kOptimal:
    case SolveStatus::kFeasible: return ExitCode::kOk;
    case SolveStatus::kInfeasible: return ExitCode::kInfeasible;
    case SolveStatus::kLimit:
    case SolveStatus::kFailure: return ExitCode::kSolverFailure;
    case SolveStatus::kInterrupted: return ExitCode::kInterrupted;
  }
  return ExitCode::kSolverFailure;
}

/// Malformed input, impossible configuration, wrong sizes: the message names the field at fault.
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

/// A well-posed request that has no solution (non-hoverable vehicle, infeasible program).
class InfeasibleError : public std::runtime_error {
 public:
  explicit InfeasibleError(const std::string& what) : std::runtime_error(what) {}
};

/// A solver failed or hit a limit; the message carries the solver's own status, and so do
/// `status()` (kLimit or kFailure) and `solver_status()` (the solver's own word, e.g. Ipopt's
/// "Maximum_Iterations_Exceeded"; empty when there is none) for front ends that report them apart.
class SolverError : public std::runtime_error {
 public:
  explicit SolverError(const std::string& what, SolveStatus status = SolveStatus::kFailure,
                       std::string solver_status = {})
      : std::runtime_error(what), status_(status), solver_status_(std::move(solver_status)) {}
  [[nodiscard]] SolveStatus status() const noexcept { return status_; }
  [[nodiscard]] const std::string& solver_status() const noexcept { return solver_status_; }

 private:
  SolveStatus status_;
  std::string solver_status_;
};

}  // namespace dodeca
