// Placeholder until its module lands.
#include "cli_common.hpp"

namespace holoplan::cli {
void add_map_commands(CLI::App&) {}
}  // namespace holoplan::cli
