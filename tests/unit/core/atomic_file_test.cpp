// The output rules of the one writer (fdi/core/atomic_file.h), each checked on the file system:
// the target's content, kind and mode afterwards, the inputs and special files untouched, and no
// temporary file left in the directory (also after a signal).
#include "fdi/core/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fdi/core/input_error.h"

namespace fdi {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "fdi_atomic_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
    clear_inputs();
  }
  void TearDown() override {
    clear_inputs();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string read(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
  }
  static void write_plain(const std::string& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
  // Names in the directory that are fdi's temporary or backup files.
  std::vector<std::string> leftovers() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n.find(".fdi-tmp.") != std::string::npos || n.find(".fdi-bak.") != std::string::npos) v.push_back(n);
    }
    return v;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, ReplacesWholeKeepsTheModeAndLeavesNoTemporary) {
  const std::string p = path("out.txt");
  write_plain(p, "old content that is longer than the new one\n");
  ASSERT_EQ(::chmod(p.c_str(), 0640), 0);
  write_text_atomic(p, "new\n");
  EXPECT_EQ(read(p), "new\n");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(AtomicFile, RefusesAnInputWhateverThePathThatNamesIt) {
  const std::string in = path("design.json");
  write_plain(in, "{\"the\": \"input\"}");
  register_input(in);
  ASSERT_EQ(::link(in.c_str(), path("hard.json").c_str()), 0);
  ASSERT_EQ(::symlink("design.json", path("soft.json").c_str()), 0);
  fs::create_directory(dir_ / "sub");
  for (const std::string& out : {in, path("hard.json"), path("soft.json"), path("sub/../design.json")}) {
    try {
      write_text_atomic(out, "C source");
      ADD_FAILURE() << out << " was written";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), out);
      EXPECT_NE(e.problem().find("is an input of this command"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(read(in), "{\"the\": \"input\"}");
  EXPECT_TRUE(fs::is_symlink(dir_ / "soft.json"));
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(AtomicFile, RefusesFifosDevicesAndDirectories) {
  const std::string fifo = path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& out : {fifo, std::string("/dev/null"), dir_.string()}) {
    EXPECT_THROW(write_text_atomic(out, "x"), InputError) << out;
    EXPECT_THROW(validate_output_path(out), InputError) << out;
  }
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  ASSERT_EQ(::lstat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(AtomicFile, WritesThroughASymlinkToItsTarget) {
  fs::create_directory(dir_ / "real");
  write_plain(path("real/log.csv"), "old");
  ASSERT_EQ(::symlink("real/log.csv", path("link.csv").c_str()), 0);
  ASSERT_EQ(::symlink("real/new.csv", path("dangling.csv").c_str()), 0);
  write_text_atomic(path("link.csv"), "new");
  write_text_atomic(path("dangling.csv"), "created");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "dangling.csv"));
  EXPECT_EQ(read(path("real/log.csv")), "new");
  EXPECT_EQ(read(path("real/new.csv")), "created");
  EXPECT_EQ(resolve_output_path(path("link.csv")), path("real/log.csv"));
  ASSERT_EQ(::symlink("loop2", path("loop1").c_str()), 0);
  ASSERT_EQ(::symlink("loop1", path("loop2").c_str()), 0);
  EXPECT_THROW(write_text_atomic(path("loop1"), "x"), InputError);
  EXPECT_TRUE(leftovers().empty());
  std::size_t n = 0;  // the target's directory holds the two files and nothing else

  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_ / "real")) ++n;
  EXPECT_EQ(n, 2u);
}

TEST_F(AtomicFile, MissingDirectoryNamesThePath) {
  const std::string out = path("no_dir/x.json");
  try {
    write_text_atomic(out, "x");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), out + ": the directory does not exist");
  }
}

TEST_F(AtomicFile, AScopedSetCommitsEverythingOrNothing) {
  write_plain(path("a.csv"), "old a");
  {
    OutputSet set;
    const ScopedOutputSet active(set);
    write_text_atomic(path("a.csv"), "new a");
    write_text_atomic(path("b.svg"), "new b");
    EXPECT_EQ(read(path("a.csv")), "old a");  // nothing replaced before the commit
    EXPECT_FALSE(fs::exists(dir_ / "b.svg"));
    EXPECT_THROW(write_text_atomic(path("b.svg"), "twice"), InputError);
    // the command fails here: the set is discarded with it
  }
  EXPECT_EQ(read(path("a.csv")), "old a");
  EXPECT_FALSE(fs::exists(dir_ / "b.svg"));
  EXPECT_TRUE(leftovers().empty());
  {
    OutputSet set;
    const ScopedOutputSet active(set);
    write_text_atomic(path("a.csv"), "new a");
    write_text_atomic(path("b.svg"), "new b");
    set.commit();
  }
  EXPECT_EQ(read(path("a.csv")), "new a");
  EXPECT_EQ(read(path("b.svg")), "new b");
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(AtomicFile, AFailedRenameRestoresTheOutputsAlreadyReplaced) {
  write_plain(path("a.csv"), "old a");
  OutputSet set;
  set.add(path("a.csv"), "new a");
  set.add(path("c.txt"), "new c");  // created by the set
  set.add(path("b.json"), "new b");
  fs::create_directory(dir_ / "b.json");  // the target turns into a directory: that rename fails
  write_plain(path("b.json/keep"), "k");
  EXPECT_THROW(set.commit(), InputError);
  EXPECT_EQ(read(path("a.csv")), "old a");
  EXPECT_FALSE(fs::exists(dir_ / "c.txt"));
  EXPECT_TRUE(fs::is_directory(dir_ / "b.json"));
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(AtomicFile, ValidatingSeveralPathsRefusesTheSameFileTwice) {
  EXPECT_NO_THROW(validate_output_paths({path("a.csv"), path("b.csv"), "-"}));
  EXPECT_THROW(validate_output_paths({path("a.csv"), dir_.string() + "/./a.csv"}), InputError);
  EXPECT_THROW(validate_output_paths({path("a.csv"), path("no_dir/b.csv")}), InputError);
}

// A signal while a temporary file exists: the handler removes it and the process dies of the signal.
TEST_F(AtomicFile, ASignalRemovesTheTemporaryFiles) {
  for (int sig : {SIGTERM, SIGINT}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      OutputSet set;
      set.add(path("big.csv"), std::string(1 << 20, 'x'));
      set.add(path("other.csv"), "y");
      ::raise(sig);
      std::_Exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status));
    if (WIFSIGNALED(status)) {
      EXPECT_EQ(WTERMSIG(status), sig);
    }
    EXPECT_TRUE(leftovers().empty());
    EXPECT_FALSE(fs::exists(dir_ / "big.csv"));
  }
}

// Standard output on /dev/full: the write fails (ENOSPC) and commit throws the writer's error
// naming "-" instead of returning as if written. In a child process whose stdout is /dev/full;
// the child reports the message through a file.
TEST_F(AtomicFile, AFailedWriteToStandardOutputThrows) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string report = path("report.txt");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (!std::freopen("/dev/full", "w", stdout)) std::_Exit(4);
    int rc = 0;
    try {
      write_text_atomic("-", std::string(1 << 16, 'x'));
    } catch (const InputError& e) {
      std::ofstream(report) << e.file() << "\n" << e.what();
      rc = 3;
    }
    std::_Exit(rc);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "0: the failed write was not reported";
  EXPECT_EQ(read(report), std::string("-\n-: standard output: write failed: ") + std::strerror(ENOSPC));
}

// Two threads writing at once (the Python module releases the GIL around writes): every file
// written whole, no temporary left (random_suffix's generator is per thread).
TEST_F(AtomicFile, TwoThreadsWriteAtOnce) {
  auto run = [&](char tag) {
    for (int i = 0; i < 200; ++i) write_text_atomic(path(std::string(1, tag) + std::to_string(i % 10) + ".txt"), std::string(100, tag));
  };
  std::thread a(run, 'a'), b(run, 'b');
  a.join();
  b.join();
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(read(path("a" + std::to_string(i) + ".txt")), std::string(100, 'a'));
    EXPECT_EQ(read(path("b" + std::to_string(i) + ".txt")), std::string(100, 'b'));
  }
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(AtomicFile, TemporaryNamesAreRecognisable) {
  OutputSet set;
  set.add(path("design.json"), "{}");
  const auto v = leftovers();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].rfind(".design.json.fdi-tmp." + std::to_string(::getpid()) + ".", 0), 0u) << v[0];
  set.discard();
  EXPECT_TRUE(leftovers().empty());
}

}  // namespace
}  // namespace fdi
