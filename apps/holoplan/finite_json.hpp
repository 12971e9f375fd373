// A JSON document about to be printed or written must hold finite numbers only: nlohmann::json
// prints NaN and infinity as null, which a reader takes for "no value".
#pragma once

#include "cli_common.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace holoplan::cli {

/// The JSON pointer ("/limit_ratio") of the first non-finite number in `j`, or "" when there is none.
inline std::string first_non_finite(const nlohmann::json& j, const std::string& at = "") {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? std::string() : (at.empty() ? "/" : at);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::string p = first_non_finite(it.value(), at + "/" + it.key()); !p.empty()) return p;
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (std::string p = first_non_finite(j[i], at + "/" + std::to_string(i)); !p.empty()) return p;
  }
  return "";
}

/// Throws CliError(code) naming `what` and the field when `j` holds a non-finite number.
inline void require_finite_json(const nlohmann::json& j, const std::string& what, int code = kExitBadInput) {
  if (const std::string p = first_non_finite(j); !p.empty())
    throw CliError(code, what + ": the result's " + p + " is not a finite number (input out of range)");
}

}  // namespace holoplan::cli
