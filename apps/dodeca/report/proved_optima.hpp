#pragma once
// The proved optima of Program V.1 in the report's optimisation section: certifications run for
// the report (a table) and the course of the largest one (bound and incumbent over time, a picture).

#include <string>

#include "command_registry.hpp"

namespace dodeca::cli {

/// The table and the picture's <img>; writes the picture into ctx.out_dir.
[[nodiscard]] std::string proved_optima_html(const ReportContext& ctx);

}  // namespace dodeca::cli
