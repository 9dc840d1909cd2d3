#include "dodeca/status.hpp"

namespace dodeca {

const char* to_string(SolveStatus s) noexcept {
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

ExitCode exit_code_for(SolveStatus s) noexcept {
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

}  // namespace dodeca
