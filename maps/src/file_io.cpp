#include "file_io.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "holoplan/maps/map_error.hpp"

namespace holoplan::maps::detail {

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw MapFileError(path, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw MapFileError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapFileError(path, "cannot open for reading");
  std::vector<std::uint8_t> bytes;
  if (st.st_size > 0) bytes.reserve(static_cast<std::size_t>(st.st_size));
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw MapFileError(path, "read error");
  return bytes;
}

std::string read_file_text(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return std::string(bytes.begin(), bytes.end());
}

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string parent_dir(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string write_temp(const std::string& path, const std::string& content) {
  std::random_device rd;
  const std::string temp = parent_dir(path) + "." + path.substr(path.find_last_of('/') + 1) + ".tmp" +
                           std::to_string(::getpid()) + "_" + std::to_string(rd() % 1000000);
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (!f) throw MapFileError(path, std::string("cannot create: ") + std::strerror(errno));
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(temp.c_str());
    throw MapFileError(path, "write failed (disk full?)");
  }
  return temp;
}

void commit_temp(const std::string& temp, const std::string& path) {
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    throw MapFileError(path, "cannot rename temporary into place: " + why);
  }
}

void remove_temp(const std::string& temp) noexcept { std::remove(temp.c_str()); }

}  // namespace holoplan::maps::detail
