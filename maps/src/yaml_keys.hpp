#pragma once
// Internal: a yaml-cpp mapping's keys with their lines, for core::check_keys (not installed).

#include <yaml-cpp/yaml.h>

#include <vector>

#include "holoplan/core/key_check.hpp"

namespace holoplan::maps::detail {

/// Every key of `mapping` in file order, repeated keys included (yaml-cpp keeps them), with 1-based lines.
inline std::vector<core::KeyAt> keys_of(const YAML::Node& mapping) {
  std::vector<core::KeyAt> keys;
  for (const auto& kv : mapping)
    keys.push_back({kv.first.IsScalar() ? kv.first.Scalar() : "?", kv.first.Mark().line + 1});
  return keys;
}

}  // namespace holoplan::maps::detail
