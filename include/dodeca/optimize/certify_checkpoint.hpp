#pragma once
/// @file The saved state of a certification (certify.hpp), so that a run killed or stopped at its
/// time limit can be resumed and still prove the same optimum: the animals whose branch and bound
/// finished, the largest bound of what was cut off in them, and the incumbent. Everything else (the
/// first pass's ordering) is recomputed from the options, which the checkpoint's fingerprint must
/// match. Files are JSON, written by write-then-rename, so a kill never leaves a half-written one.

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/lattice.hpp"

namespace dodeca::optimize {

struct CertifyOptions;

struct CertifyCheckpoint {
  std::string fingerprint;         ///< certify_fingerprint() of the run that wrote it
  std::vector<ModuleSpec> best;    ///< the incumbent (empty: none yet)
  /// Largest bound of a node or animal cut off, and of a scored candidate's certified upper value,
  /// over the finished animals: the bound of all of them together.
  double done_bound = -std::numeric_limits<double>::infinity();
  std::vector<std::vector<LatticePoint>> done;  ///< the finished animals (their lattice points)
  double seconds = 0.0;            ///< time spent by every run so far
  long long nodes = 0;             ///< nodes bounded by every run so far
};

/// What a proof is of, as text: modules, objective, gap, directions, constraints and module
/// parameters. A checkpoint resumes only a run with the same fingerprint.
[[nodiscard]] std::string certify_fingerprint(const CertifyOptions& o, const ModuleParams& params);

[[nodiscard]] nlohmann::json to_json(const CertifyCheckpoint& c);
/// @throws InputError naming `where` and the key at fault.
[[nodiscard]] CertifyCheckpoint checkpoint_from_json(const nlohmann::json& j, const std::string& where);

/// Writes the checkpoint to `path` (temporary file, then rename). @throws InputError naming the file.
void save_checkpoint(const CertifyCheckpoint& c, const std::string& path);
/// @throws InputError naming the file if it cannot be read or is not a checkpoint.
[[nodiscard]] CertifyCheckpoint load_checkpoint(const std::string& path);

}  // namespace dodeca::optimize
