#pragma once
/// \file key_check.hpp
/// Checks the keys of one mapping read from a file (YAML or alike) against the keys the reader knows:
/// an unknown key or a key given twice is an error, with the line and, for a likely typo, the known key
/// it is nearest to. The interface takes plain (key, line) pairs so that any parser can feed it.

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace holoplan::core {

/// One key of a mapping and the 1-based line it is on (0 when the parser does not know it).
struct KeyAt {
  std::string key;
  int line = 0;
};

/// Levenshtein distance: the fewest single-character insertions, deletions and substitutions that
/// turn `a` into `b`.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The key in `known` nearest to `key` when it is near enough to be a typo of it (at most two edits,
/// or a third of the key's length for long keys), else "". Ties go to the first in `known`.
inline std::string nearest_key(std::string_view key, const std::vector<std::string>& known) {
  const std::size_t allowed = std::max<std::size_t>(2, key.size() / 3);
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const std::string& candidate : known) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

/// Empty when every key is in `known` and none repeats; else one line for the first problem found, in
/// file order, e.g. "line 7: unknown key 'rod_jerks' in limits (did you mean 'rod_jerk'?)" or
/// "line 9: duplicate key 'rod_speed' in limits (first on line 4)". `where` names the mapping in the
/// message ("" for the top level). The caller puts the file name in front.
inline std::string check_keys(const std::vector<KeyAt>& keys, const std::vector<std::string>& known,
                              std::string_view where = {}) {
  const std::string in = where.empty() ? std::string() : " in " + std::string(where);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const KeyAt& k = keys[i];
    const std::string at = k.line > 0 ? "line " + std::to_string(k.line) + ": " : std::string();
    if (std::find(known.begin(), known.end(), k.key) == known.end()) {
      std::string message = at + "unknown key '" + k.key + "'" + in;
      if (const std::string near = nearest_key(k.key, known); !near.empty()) {
        message += " (did you mean '" + near + "'?)";
      } else {
        std::string list;
        for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
        message += " (known keys: " + list + ")";
      }
      return message;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (keys[j].key == k.key) {
        std::string message = at + "duplicate key '" + k.key + "'" + in;
        if (keys[j].line > 0) message += " (first on line " + std::to_string(keys[j].line) + ")";
        return message;
      }
    }
  }
  return {};
}

}  // namespace holoplan::core
