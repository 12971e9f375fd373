#pragma once
/// \file link_key.hpp
/// The link's pre-shared key on disk: one line of 64 hex digits in a file only its owner may read,
/// as ssh insists for a private key.

#include "holoplan/executor/protocol.hpp"

#include <string>

namespace holoplan::executor {

/// Reads a key file. Throws std::invalid_argument, naming the file, when it cannot be opened, is
/// not a regular file, is readable or writable by group or others (mode & 077), or does not hold
/// exactly 64 hex digits (an optional trailing newline allowed).
LinkKey load_key_file(const std::string& path);

/// Writes a new random key to `path`, created with mode 0600. Refuses (std::invalid_argument) an
/// existing path, and removes the file it created when the write fails.
void write_new_key_file(const std::string& path);

}  // namespace holoplan::executor
