#pragma once
// Base64 for the tool's outputs that embed binary data in text (the view page's map image, MCAP grid cells).

#include <string>

namespace holoplan::cli {

/// Standard base64 (RFC 4648 alphabet, with padding) of `bytes`, by libsodium.
std::string base64(const std::string& bytes);

}  // namespace holoplan::cli
