#include "holoplan/executor/link_key.hpp"

#include <sodium.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace holoplan::executor {
namespace {

constexpr std::size_t kHexSize = 2 * kKeySize;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::invalid_argument("key file " + path + ": " + why);
}

// Closes the descriptor on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

LinkKey load_key_file(const std::string& path) {
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) fail(path, std::strerror(errno));
  struct stat st {};
  // The descriptor's own mode, so that the file checked is the file read.
  if (::fstat(f.fd, &st) != 0) fail(path, std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(path, "not a regular file");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    fail(path, std::string("permissions ") + mode + " are too open: a key must be readable by its owner only (chmod 600 " +
                   path + ")");
  }
  char text[kHexSize + 3] = {};
  ssize_t n = 0, got;
  while (n < static_cast<ssize_t>(sizeof text) && (got = ::read(f.fd, text + n, sizeof text - static_cast<std::size_t>(n))) > 0)
    n += got;
  if (got < 0) fail(path, std::strerror(errno));
  std::size_t len = static_cast<std::size_t>(n);
  if (len > 0 && text[len - 1] == '\n') --len;
  std::array<std::uint8_t, kKeySize> bytes{};
  std::size_t decoded = 0;
  const char* end = nullptr;
  const bool ok = len == kHexSize &&
                  sodium_hex2bin(bytes.data(), bytes.size(), text, len, nullptr, &decoded, &end) == 0 &&
                  decoded == kKeySize && end == text + len;
  sodium_memzero(text, sizeof text);
  if (!ok) fail(path, "expected one line of 64 hex digits (a 32-byte key, as `holoplan keygen` writes)");
  LinkKey key(bytes);
  sodium_memzero(bytes.data(), bytes.size());
  return key;
}

void write_new_key_file(const std::string& path) {
  const LinkKey key = LinkKey::generate();
  Fd f{::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600)};
  if (f.fd < 0) {
    if (errno == EEXIST) fail(path, "already exists: refusing to overwrite a key");
    fail(path, std::strerror(errno));
  }
  char text[kHexSize + 2];
  sodium_bin2hex(text, kHexSize + 1, key.bytes().data(), kKeySize);
  text[kHexSize] = '\n';
  // The mode is set on the descriptor too: a umask must not matter, and it must never be wider.
  const bool ok = ::fchmod(f.fd, 0600) == 0 && ::write(f.fd, text, kHexSize + 1) == static_cast<ssize_t>(kHexSize + 1) &&
                  ::fsync(f.fd) == 0;
  const int err = errno;
  sodium_memzero(text, sizeof text);
  if (!ok) {
    ::unlink(path.c_str());  // the file this call created, never one that was there
    fail(path, std::strerror(err));
  }
}

}  // namespace holoplan::executor
