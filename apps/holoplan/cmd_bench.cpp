// Placeholder until its module lands.
#include "cli_common.hpp"

namespace holoplan::cli {
void add_bench_command(CLI::App&) {}
}  // namespace holoplan::cli
