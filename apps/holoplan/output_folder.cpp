#include "output_folder.hpp"

#include "cli_common.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <system_error>

namespace holoplan::cli {
namespace fs = std::filesystem;

namespace {

// Absolute and lexically normal, without a trailing separator ("DIR/" and "DIR" are the same folder).
fs::path normalised(const std::string& text) {
  fs::path p = fs::absolute(fs::path(text)).lexically_normal();
  if (!p.has_filename() && p != p.root_path()) p = p.parent_path();
  return p;
}

fs::path canonical_or_self(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  if (ec) return p;
  if (!c.has_filename() && c != c.root_path()) c = c.parent_path();
  return c;
}

// `a` is `b` or one of its ancestors.
bool is_same_or_ancestor(const fs::path& a, const fs::path& b) {
  return std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first == a.end();
}

// The last component as written ("x/./" -> "."), to refuse "." and ".." by name.
std::string last_component(const std::string& text) {
  fs::path p(text);
  while (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p.filename().string();
}

struct Manifest {
  bool present = false;
  bool readable = false;
  std::string command;
  bool lists_files = false;
  std::vector<std::string> files;
};

Manifest read_manifest(const fs::path& folder) {
  Manifest m;
  const fs::path file = folder / kOutputManifest;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return m;
  m.present = true;
  try {
    std::ifstream in(file);
    const nlohmann::json j = nlohmann::json::parse(in);
    m.command = j.at("command").get<std::string>();
    if (j.contains("files")) {
      m.lists_files = true;
      m.files = j.at("files").get<std::vector<std::string>>();
    }
    m.readable = true;
  } catch (const std::exception&) {
    m.readable = false;
  }
  return m;
}

void write_manifest(const fs::path& folder, const std::string& command, const std::vector<std::string>* files,
                    const std::string& option) {
  nlohmann::json j = {{"command", command}, {"written_by", "holoplan " + command}};
  if (files) j["files"] = *files;
  const fs::path file = folder / kOutputManifest;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << j.dump(2) << "\n";
  out.flush();
  if (!out) throw CliError(kExitBadInput, option + " " + folder.string() + ": cannot write " + kOutputManifest);
}

// The first path component of a manifest entry ("plots/a.png" -> "plots").
std::string top_component(const std::string& entry) {
  const fs::path p = fs::path(entry).lexically_normal();
  return p.empty() ? std::string() : p.begin()->string();
}

// Every entry of `folder` is one of `names`.
bool holds_only(const fs::path& folder, const std::vector<std::string>& names) {
  if (names.empty()) return false;
  const std::set<std::string> allowed(names.begin(), names.end());
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
    if (!allowed.count(e.path().filename().string())) return false;
  return !ec;
}

// A fresh folder named after `base` beside it ("<parent>/.<name>.<tag>-XXXXXX").
fs::path make_sibling_folder(const fs::path& base, const std::string& tag) {
  std::string templ = (base.parent_path() / ("." + base.filename().string() + "." + tag + "-XXXXXX")).string();
  if (!::mkdtemp(templ.data())) return {};
  return fs::path(templ);
}

}  // namespace

void check_output_folder(const std::string& folder, const std::string& command, const std::string& option,
                         const LegacyOutput& legacy) {
  const std::string what = option + " " + folder;
  if (folder.empty()) throw CliError(kExitBadInput, option + ": give a folder name");
  const std::string last = last_component(folder);
  if (last == "." || last == "..")
    throw CliError(kExitBadInput, what + ": refusing to write the folder '" + last + "'; name a new folder");
  const fs::path target = normalised(folder);
  const fs::path real = canonical_or_self(target);
  if (real == real.root_path()) throw CliError(kExitBadInput, what + ": refusing to write the root folder");
  std::error_code ec;
  const fs::path cwd = canonical_or_self(fs::current_path(ec));
  if (!ec && is_same_or_ancestor(real, cwd))
    throw CliError(kExitBadInput, what + ": refusing to write the working folder or one of its ancestors; name a new folder");
  if (const char* home = std::getenv("HOME"); home && *home) {
    if (is_same_or_ancestor(real, canonical_or_self(fs::path(home))))
      throw CliError(kExitBadInput, what + ": refusing to write the home folder or one of its ancestors; name a new folder");
  }
  const fs::file_status status = fs::status(target, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) throw CliError(kExitBadInput, what + ": exists and is not a folder");
  if (fs::is_empty(target, ec)) return;
  if (ec) throw CliError(kExitBadInput, what + ": cannot read the folder: " + ec.message());
  const Manifest m = read_manifest(target);
  if (!m.present) {
    if (!legacy.marker.empty() && fs::exists(target / legacy.marker)) return;
    if (holds_only(target, legacy.files)) return;
    throw CliError(kExitBadInput, what + ": folder is not empty and is not a previous output of `holoplan " + command +
                                      "` (it has no " + kOutputManifest + "); give a new or empty folder");
  }
  if (!m.readable) throw CliError(kExitBadInput, what + ": its " + std::string(kOutputManifest) + " cannot be read; give a new or empty folder");
  if (m.command != command)
    throw CliError(kExitBadInput, what + ": folder holds the output of `holoplan " + m.command + "`, not of `holoplan " +
                                      command + "`; give another folder");
  if (!m.lists_files) return;
  std::set<std::string> listed;
  for (const std::string& f : m.files) listed.insert(top_component(f));
  for (const fs::directory_entry& e : fs::directory_iterator(target, ec)) {
    const std::string name = e.path().filename().string();
    if (name != kOutputManifest && !listed.count(name))
      throw CliError(kExitBadInput, what + ": folder holds '" + name + "', which `holoplan " + command +
                                        "` did not write; move it away or give another folder");
  }
}

OutputFolder::OutputFolder(const std::string& target, std::string command, const std::string& option,
                           LegacyOutput legacy)
    : target_text_(target), command_(std::move(command)), option_(option), legacy_(std::move(legacy)) {
  check_output_folder(target, command_, option_, legacy_);
  target_ = normalised(target);
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec)
    throw CliError(kExitBadInput, option_ + " " + target + ": cannot create folder " + target_.parent_path().string() +
                                      ": " + ec.message());
  staging_ = make_sibling_folder(target_, "holoplan-staging");
  if (staging_.empty())
    throw CliError(kExitBadInput, option_ + " " + target + ": cannot write in " + target_.parent_path().string() + ": " +
                                      std::strerror(errno));
}

OutputFolder::~OutputFolder() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // created by this object, holds only what the command wrote
}

void OutputFolder::commit(const std::vector<std::string>& files) {
  const std::string what = option_ + " " + target_text_;
  write_manifest(staging_, command_, &files, option_);
  check_output_folder(target_text_, command_, option_, legacy_);  // again: it may have changed meanwhile
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target_, ec))) {
    fs::rename(staging_, target_, ec);
    if (ec) throw CliError(kExitBadInput, what + ": cannot move the output into place: " + ec.message());
    committed_ = true;
    return;
  }
  Manifest old = read_manifest(target_);
  if (!old.present && holds_only(target_, legacy_.files)) old.files = legacy_.files;
  const fs::path aside = make_sibling_folder(target_, "holoplan-old");
  if (aside.empty()) throw CliError(kExitBadInput, what + ": cannot write beside it: " + std::strerror(errno));
  fs::rename(target_, aside, ec);
  if (ec) {
    fs::remove(aside);
    throw CliError(kExitBadInput, what + ": cannot replace the previous output: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(target_, ignored);
    fs::rename(aside, target_, ignored);
    throw CliError(kExitBadInput, what + ": cannot move the output into place: " + ec.message());
  }
  committed_ = true;
  // Only what the previous run listed is deleted; deeper entries first, then folders left empty.
  std::vector<fs::path> doomed;
  for (const std::string& f : old.files) {
    const fs::path rel = fs::path(f).lexically_normal();
    if (rel.empty() || rel.is_absolute() || *rel.begin() == "..") continue;
    doomed.push_back(rel);
  }
  std::sort(doomed.begin(), doomed.end(), [](const fs::path& a, const fs::path& b) {
    return std::distance(a.begin(), a.end()) > std::distance(b.begin(), b.end());
  });
  for (const fs::path& rel : doomed) {
    fs::remove(aside / rel, ec);  // not recursive: a folder goes only when it is empty
    for (fs::path up = rel.parent_path(); !up.empty(); up = up.parent_path()) fs::remove(aside / up, ec);
  }
  fs::remove(aside / kOutputManifest, ec);
  if (!fs::remove(aside, ec))
    std::cerr << "holoplan: kept " << aside.string() << ": it holds files the previous output did not list\n";
}

InPlaceOutputFolder::InPlaceOutputFolder(const std::string& target, const std::string& command,
                                         const std::string& option, const LegacyOutput& legacy) {
  check_output_folder(target, command, option, legacy);
  target_ = normalised(target);
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    was_empty_ = fs::is_empty(target_, ec);
  } else {
    for (fs::path p = target_; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      created_top_ = p;
      if (p == p.root_path()) break;
    }
  }
  fs::create_directories(target_, ec);
  if (ec) throw CliError(kExitBadInput, option + " " + target + ": cannot create folder: " + ec.message());
  if (!read_manifest(target_).present) write_manifest(target_, command, nullptr, option);
}

void InPlaceOutputFolder::discard() {
  std::error_code ec;
  if (!created_top_.empty()) {
    fs::remove_all(created_top_, ec);  // created by this object
  } else if (was_empty_) {
    for (const fs::directory_entry& e : fs::directory_iterator(target_, ec)) fs::remove_all(e.path(), ec);
  }
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  for (const Entry& e : entries_) ::unlink(e.temporary.c_str());
}

std::string OutputFiles::add(const std::string& path, const std::string& option) {
  const std::string what = option + " " + path;
  if (path.empty()) throw CliError(kExitBadInput, option + ": give a file name");
  const fs::path p(path);
  std::error_code ec;
  if (!p.has_filename() || fs::is_directory(p, ec)) throw CliError(kExitBadInput, what + ": is a folder, not a file");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir, ec)) throw CliError(kExitBadInput, what + ": folder " + dir.string() + " does not exist");
  const fs::path real = canonical_or_self(fs::absolute(p));
  for (const Entry& e : entries_)
    if (canonical_or_self(fs::absolute(e.target)) == real)
      throw CliError(kExitBadInput, e.option + " and " + option + " name the same file " + path);
  // The temporary keeps the extension: some writers pick their format by it.
  const std::string stem = p.stem().string(), ext = p.extension().string();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string temporary = (dir / ("." + stem + ".holoplan-" + std::to_string(::getpid()) + "-" +
                                          std::to_string(entries_.size()) + "-" + std::to_string(attempt) + ext))
                                      .string();
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST) continue;
    if (fd < 0) throw CliError(kExitBadInput, what + ": cannot write in " + dir.string() + ": " + std::strerror(errno));
    ::close(fd);
    entries_.push_back({path, temporary, option});
    return temporary;
  }
  throw CliError(kExitBadInput, what + ": cannot find a free temporary name in " + dir.string());
}

void OutputFiles::commit() {
  for (const Entry& e : entries_) {
    std::error_code ec;
    fs::rename(e.temporary, e.target, ec);
    if (ec) throw CliError(kExitBadInput, e.option + " " + e.target + ": cannot write: " + ec.message());
  }
  committed_ = true;
}

}  // namespace holoplan::cli
