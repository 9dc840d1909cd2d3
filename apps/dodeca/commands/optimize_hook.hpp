#pragma once
// How another front end (dodeca-mpi) runs the `optimize` verb in each of its processes: it
// adjusts the request (island index, exchange), the start file path and says which process prints.

#include <functional>
#include <string>

#include "dodeca/api/optimize.hpp"

namespace dodeca::cli {

struct OptimizeHook {
  std::function<std::string(const std::string&)> start_path;  ///< maps --start (e.g. per process)
  std::function<void(api::OptimizeRequest&)> prepare;         ///< called on the parsed request
  std::function<void(api::OptimizeReport&)> finish;           ///< called on every process's report
  bool primary = true;  ///< this process prints progress and the result and writes -o
};

/// The hook of this executable (default: one process, nothing changed).
[[nodiscard]] OptimizeHook& optimize_hook();

}  // namespace dodeca::cli
