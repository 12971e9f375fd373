#include "base64.hpp"

#include <sodium.h>

#include <stdexcept>

namespace holoplan::cli {

std::string base64(const std::string& bytes) {
  static const bool ready = sodium_init() >= 0;
  if (!ready) throw std::runtime_error("libsodium could not be initialised");
  const std::size_t length = sodium_base64_ENCODED_LEN(bytes.size(), sodium_base64_VARIANT_ORIGINAL);
  std::string out(length, '\0');  // the length counts the terminating NUL
  sodium_bin2base64(out.data(), length, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                    sodium_base64_VARIANT_ORIGINAL);
  out.resize(length - 1);
  return out;
}

}  // namespace holoplan::cli
