// The link's key options shared by `sim`, `execute` and `demo`: --key-file PATH or an explicit --insecure.
#pragma once

#include "cli_common.hpp"

#include "holoplan/executor/link_key.hpp"

#include <cstdio>
#include <string>

namespace holoplan::cli {

struct LinkKeyOptions {
  std::string key_file;
  bool insecure = false;
};

inline void add_link_key_options(CLI::App* cmd, LinkKeyOptions& o) {
  cmd->add_option("--key-file", o.key_file, "Pre-shared link key (holoplan keygen --out PATH; mode 0600)");
  cmd->add_flag("--insecure", o.insecure, "Run the link without authentication: anyone on the network can drive the vehicle");
}

/// The key the options name. No key is refused unless --insecure was given, which warns on stderr.
inline executor::LinkKey link_key_from(const LinkKeyOptions& o, const std::string& command) {
  if (!o.key_file.empty() && o.insecure) throw CliError(kExitBadInput, command + ": give --key-file or --insecure, not both");
  if (o.insecure) {
    std::fprintf(stderr, "%s: warning: --insecure: the link is not authenticated; anyone who can send to it can drive the vehicle\n",
                 command.c_str());
    return {};
  }
  if (o.key_file.empty())
    throw CliError(kExitBadInput, command + ": no --key-file: make one with `holoplan keygen --out PATH` and give it to both ends "
                                            "(or --insecure to run an unauthenticated link)");
  try {
    return executor::load_key_file(o.key_file);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, command + ": --key-file: " + e.what());
  }
}

}  // namespace holoplan::cli
