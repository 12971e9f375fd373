#pragma once
// Internal helpers shared by the readers and writers (not installed).

#include <cstdint>
#include <string>
#include <vector>

namespace holoplan::maps::detail {

/// Whole file as bytes; throws MapFileError naming `path` if it is missing, a folder or unreadable.
std::vector<std::uint8_t> read_file_bytes(const std::string& path);
std::string read_file_text(const std::string& path);

/// `v` as a short decimal for messages ("0.001", "1e+308").
std::string number_text(double v);

/// Folder part of `path` ("" if none) and the lower-case extension with its dot (".yaml").
std::string parent_dir(const std::string& path);
std::string lower_extension(const std::string& path);

/// Writes `content` to a fresh temporary beside `path` and returns the temporary's name; the caller
/// renames it into place with commit_temp, or removes it. Throws MapFileError.
std::string write_temp(const std::string& path, const std::string& content);
void commit_temp(const std::string& temp, const std::string& path);
void remove_temp(const std::string& temp) noexcept;

}  // namespace holoplan::maps::detail
