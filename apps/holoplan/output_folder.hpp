// Where the subcommands write: whole folders (demo, map generate, bench) and sets of files (plan,
// timing, render), so that a command never deletes what it did not write and leaves either all its
// outputs or none.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace holoplan::cli {

/// Name of the manifest a folder-writing command leaves in its folder: JSON {"command", "files"}.
inline constexpr const char* kOutputManifest = ".holoplan-output";

/// How a command recognises its own output written before manifests existed.
struct LegacyOutput {
  std::string marker;              ///< a file whose presence marks it (bench.json for bench); empty: none
  std::vector<std::string> files;  ///< or: it holds only these names (demo, map generate); they are its files
};

/// Throws CliError(kExitBadInput) naming `option` when `folder` may not be written by `command`:
/// empty, ".", "..", "/", the home folder or one of its ancestors, the working folder or one of its
/// ancestors, not a folder, or a non-empty folder that is not a previous output of `command` (its
/// manifest names another command, or it holds files the manifest does not list). A missing folder
/// is fine, and so is a folder `legacy` recognises.
void check_output_folder(const std::string& folder, const std::string& command, const std::string& option,
                         const LegacyOutput& legacy = {});

/// A folder one command writes as a whole: built in a staging folder beside the target, which
/// replaces the target (or a previous output of the same command) only in commit(). Destroying an
/// uncommitted OutputFolder removes the staging folder, which it created.
class OutputFolder {
 public:
  /// Checks the target (check_output_folder) and creates the staging folder; throws CliError.
  OutputFolder(const std::string& target, std::string command, const std::string& option = "--out",
               LegacyOutput legacy = {});
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Path of `name` inside the staging folder, to write to before commit().
  std::string file(const std::string& name) const { return (staging_ / name).string(); }
  /// The target as given (for messages).
  const std::string& target() const { return target_text_; }

  /// Writes the manifest listing `files` (relative to the folder), moves a previous output aside,
  /// renames the staging folder into place, and then deletes only the files the old manifest lists
  /// (or, for a legacy output, the names LegacyOutput::files gives), and the set-aside folder once empty. Throws CliError(kExitBadInput) when the folder cannot be
  /// replaced; the target is then as it was.
  void commit(const std::vector<std::string>& files);

 private:
  std::string target_text_;
  std::string command_;
  std::string option_;
  LegacyOutput legacy_;
  std::filesystem::path target_;   ///< absolute, normalised, no trailing slash
  std::filesystem::path staging_;
  bool committed_ = false;
};

/// A folder a command writes into in place over several runs (bench resumes into its --out):
/// checks it (check_output_folder), creates it when missing and writes its manifest. discard()
/// removes what this object created, for a command that fails before it produced anything.
class InPlaceOutputFolder {
 public:
  InPlaceOutputFolder(const std::string& target, const std::string& command, const std::string& option,
                      const LegacyOutput& legacy = {});
  /// Removes the folder (and missing parents) when this object created it, or else the entries that
  /// appeared in a folder that was empty; a folder that already held an output is left as it is.
  void discard();

 private:
  std::filesystem::path target_;
  std::filesystem::path created_top_;  ///< outermost folder this object created; empty if none
  bool was_empty_ = false;
};

/// The files one command writes, committed together: add() checks each target up front and hands
/// out a temporary beside it; commit() renames all temporaries into place. Destroying an uncommitted
/// OutputFiles removes its temporaries, so a failing command leaves none of its outputs.
class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  /// Registers `path` (given by `option`) and returns the temporary to write instead (same folder,
  /// same extension). Throws CliError(kExitBadInput) naming the option when the path is empty, a
  /// folder, the same file as another output, or in a folder that is missing or not writable.
  std::string add(const std::string& path, const std::string& option);

  /// Renames every temporary onto its target. Throws CliError(kExitBadInput) when a rename fails.
  void commit();

 private:
  struct Entry {
    std::string target, temporary, option;
  };
  std::vector<Entry> entries_;
  bool committed_ = false;
};

}  // namespace holoplan::cli
