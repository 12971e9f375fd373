// The output folder and output file rules (issue 22 items 1, 2 and 14), on the helper itself.
#include <gtest/gtest.h>

#include "cli_common.hpp"
#include "cli_runner.hpp"
#include "output_folder.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

namespace holoplan::cli {
namespace {
namespace fs = std::filesystem;
using holoplan::testing::make_temp_dir;
using holoplan::testing::read_only_dir;

void touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// Runs `f` and returns the CliError's message; fails the test when it does not throw one with code 2.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const CliError& e) {
    EXPECT_EQ(e.exit_code, kExitBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no CliError";
  return {};
}

// Changes the working folder for one test and restores it.
struct InFolder {
  explicit InFolder(const fs::path& dir) : old(fs::current_path()) { fs::current_path(dir); }
  ~InFolder() { fs::current_path(old); }
  fs::path old;
};

TEST(OutputFolder, RefusesDotDotDotRootHomeAndTheWorkingFolderWithItsAncestors) {
  const fs::path root = make_temp_dir("of_refuse");
  fs::create_directories(root / "cwd" / "sub");
  const InFolder here(root / "cwd");
  const std::string home = (root / "home").string();
  fs::create_directories(home);
  const char* old_home = std::getenv("HOME");
  const std::string saved_home = old_home ? old_home : "";
  ::setenv("HOME", home.c_str(), 1);
  for (const std::string& target : std::vector<std::string>{".", "./", "..", "../", "/", "sub/..", "sub/../", (root / "cwd").string(),
                                   (root / "cwd/").string(), root.string(), home, home + "/", "/tmp/.."}) {
    const std::string message = refusal([&] { check_output_folder(target, "demo", "--out"); });
    EXPECT_NE(message.find("--out " + target), std::string::npos) << message;
    EXPECT_NE(message.find("refusing"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(check_output_folder("sub/new", "demo", "--out"));
  EXPECT_NO_THROW(check_output_folder("sub", "demo", "--out"));  // empty
  ::setenv("HOME", saved_home.c_str(), 1);
  EXPECT_TRUE(fs::exists(root / "cwd" / "sub"));
}

TEST(OutputFolder, RefusesAFileAndAForeignNonEmptyFolder) {
  const fs::path root = make_temp_dir("of_foreign");
  touch(root / "file");
  EXPECT_NE(refusal([&] { check_output_folder((root / "file").string(), "demo", "--out"); }).find("not a folder"),
            std::string::npos);
  fs::create_directories(root / "theirs");
  touch(root / "theirs" / "notes.txt");
  for (const std::string& t : {(root / "theirs").string(), (root / "theirs").string() + "/"})
    EXPECT_NE(refusal([&] { check_output_folder(t, "demo", "--out"); }).find("not a previous output"), std::string::npos);
  EXPECT_TRUE(fs::exists(root / "theirs" / "notes.txt"));
}

TEST(OutputFolder, CommitCreatesTheFolderWithAManifestAndLeavesNoStaging) {
  const fs::path root = make_temp_dir("of_commit");
  const InFolder here(root);
  {
    OutputFolder out("a/b/run/", "demo");  // relative, with a trailing slash, missing parents
    touch(out.file("one.txt"), "1");
    out.commit({"one.txt"});
  }
  EXPECT_EQ(names_in(root / "a" / "b"), std::set<std::string>{"run"});
  EXPECT_EQ(names_in(root / "a" / "b" / "run"), (std::set<std::string>{"one.txt", kOutputManifest}));
}

TEST(OutputFolder, ReplacesAPreviousOutputWholeAndDeletesOnlyWhatItListed) {
  const fs::path root = make_temp_dir("of_replace");
  const std::string target = (root / "run").string();
  {
    OutputFolder out(target, "demo");
    touch(out.file("old.txt"));
    touch(out.file("both.txt"), "old");
    out.commit({"old.txt", "both.txt"});
  }
  {
    OutputFolder out(target + "/", "demo");
    touch(out.file("both.txt"), "new");
    out.commit({"both.txt"});
  }
  EXPECT_EQ(names_in(target), (std::set<std::string>{"both.txt", kOutputManifest}));
  std::ifstream in(target + "/both.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "new");
  EXPECT_EQ(names_in(root), std::set<std::string>{"run"});  // nothing set aside is left
}

TEST(OutputFolder, APreviousOutputHoldingAForeignFileOrAnotherCommandsIsRefused) {
  const fs::path root = make_temp_dir("of_mixed");
  const std::string target = (root / "run").string();
  {
    OutputFolder out(target, "demo");
    touch(out.file("a.txt"));
    out.commit({"a.txt"});
  }
  touch(fs::path(target) / "mine.txt");
  EXPECT_NE(refusal([&] { OutputFolder again(target, "demo"); }).find("'mine.txt'"), std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(target) / "mine.txt"));
  fs::remove(fs::path(target) / "mine.txt");
  EXPECT_NE(refusal([&] { OutputFolder other(target, "map generate"); }).find("holoplan demo"), std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(target) / "a.txt"));
}

TEST(OutputFolder, AnUncommittedOutputLeavesTheTargetAsItWas) {
  const fs::path root = make_temp_dir("of_abort");
  {
    OutputFolder out((root / "run").string(), "demo");
    touch(out.file("half.txt"));
  }
  EXPECT_TRUE(fs::is_empty(root));
}

// A folder written before manifests existed is recognised by its names and replaced; one name more
// and it is refused.
TEST(OutputFolder, ALegacyOutputHoldingOnlyTheCommandsNamesIsReplaced) {
  const fs::path root = make_temp_dir("of_legacy");
  const LegacyOutput legacy{"", {"a.csv", "b.png"}};
  fs::create_directories(root / "old");
  touch(root / "old" / "a.csv");
  {
    OutputFolder out((root / "old").string(), "demo", "--out", legacy);
    touch(out.file("b.png"));
    out.commit({"b.png"});
  }
  EXPECT_EQ(names_in(root / "old"), (std::set<std::string>{"b.png", kOutputManifest}));
  EXPECT_EQ(names_in(root), std::set<std::string>{"old"});
  fs::create_directories(root / "mixed");
  touch(root / "mixed" / "a.csv");
  touch(root / "mixed" / "c.txt");
  refusal([&] { OutputFolder out((root / "mixed").string(), "demo", "--out", legacy); });
  EXPECT_EQ(names_in(root / "mixed"), (std::set<std::string>{"a.csv", "c.txt"}));
}

TEST(InPlaceOutputFolder, DiscardRemovesOnlyWhatItCreated) {
  const fs::path root = make_temp_dir("of_inplace");
  {
    InPlaceOutputFolder f((root / "new" / "bench").string(), "bench", "--out");
    touch(root / "new" / "bench" / "runs.csv");
    f.discard();
  }
  EXPECT_TRUE(fs::is_empty(root));
  fs::create_directories(root / "old");
  touch(root / "old" / "bench.json");  // a bench output from before manifests
  {
    InPlaceOutputFolder f((root / "old").string(), "bench", "--out", LegacyOutput{"bench.json", {}});
    f.discard();
  }
  EXPECT_TRUE(fs::exists(root / "old" / "bench.json"));
  EXPECT_TRUE(fs::exists(root / "old" / kOutputManifest));
  fs::create_directories(root / "theirs");
  touch(root / "theirs" / "x");
  refusal([&] { InPlaceOutputFolder f((root / "theirs").string(), "bench", "--out", LegacyOutput{"bench.json", {}}); });
}

TEST(OutputFiles, ChecksEveryTargetUpFrontAndWritesAllOrNone) {
  const fs::path root = make_temp_dir("of_files");
  const std::string a = (root / "a.csv").string(), b = (root / "b.png").string();
  {
    OutputFiles files;
    const std::string ta = files.add(a, "--path-out");
    EXPECT_EQ(fs::path(ta).extension(), ".csv");
    touch(ta);
    EXPECT_NE(refusal([&] { files.add((root / "missing" / "t.csv").string(), "--out"); }).find("--out"),
              std::string::npos);
    EXPECT_NE(refusal([&] { files.add(read_only_dir("of_ro") + "/t.csv", "--out"); }).find("cannot write"),
              std::string::npos);
    EXPECT_NE(refusal([&] { files.add(a, "--out"); }).find("same file"), std::string::npos);
    EXPECT_NE(refusal([&] { files.add(root.string(), "--out"); }).find("folder"), std::string::npos);
  }
  EXPECT_TRUE(fs::is_empty(root));  // not committed: no temporary, no target
  {
    OutputFiles files;
    touch(files.add(a, "--path-out"), "a");
    touch(files.add(b, "--profiles"), "b");
    files.commit();
  }
  EXPECT_EQ(names_in(root), (std::set<std::string>{"a.csv", "b.png"}));
}

}  // namespace
}  // namespace holoplan::cli
