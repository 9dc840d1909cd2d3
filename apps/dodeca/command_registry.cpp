#include "command_registry.hpp"

namespace dodeca::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> r;
  return r;
}

std::vector<ReportEntry>& report_registry() {
  static std::vector<ReportEntry> r;
  return r;
}

}  // namespace dodeca::cli
