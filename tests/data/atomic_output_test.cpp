// Atomic outputs: existing outputs refused unless forced, and no half-written output or
// temporary sibling left behind, also when filling the output fails.
#include "seqsync/data/atomic_output.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../file_util.hpp"
#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

namespace fs = std::filesystem;
using seqsync::test::listing;
using seqsync::test::read;
using seqsync::test::write;

class AtomicOutputTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("seqsync_atomic_output_test-" + std::to_string(::getpid()) + "-" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AtomicOutputTest, WritesNewFile) {
  write_file_atomically(dir_ / "m.json", "content\n", false);
  EXPECT_EQ(read(dir_ / "m.json"), "content\n");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"m.json"}));
}

TEST_F(AtomicOutputTest, RefusesExistingFileUnlessForced) {
  const fs::path path = dir_ / "m.json";
  write(path, "old");
  try {
    write_file_atomically(path, "new", false);
    ADD_FAILURE() << "overwrote without force";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(e.message().find("--force"), std::string::npos) << e.message();
  }
  EXPECT_EQ(read(path), "old");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"m.json"}));

  write_file_atomically(path, "new", true);
  EXPECT_EQ(read(path), "new");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"m.json"}));
}

TEST_F(AtomicOutputTest, EmptyContent) {
  write_file_atomically(dir_ / "empty", "", false);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "empty"));
  EXPECT_EQ(fs::file_size(dir_ / "empty"), 0u);
}

TEST_F(AtomicOutputTest, FileRefusesFolderAndMissingParent) {
  fs::create_directory(dir_ / "sub");
  EXPECT_THROW(write_file_atomically(dir_ / "sub", "x", true), InputError);
  EXPECT_TRUE(fs::is_directory(dir_ / "sub"));
  try {
    write_file_atomically(dir_ / "nope" / "m.json", "x", false);
    ADD_FAILURE() << "wrote into a missing folder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir_ / "nope" / "m.json").string());
    EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.message();
  }
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"sub"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "sub"));
}

// A file system that refuses the write is the machine's failure, not the input's: MachineError
// naming the output, and nothing left behind. (/proc refuses new entries even for root.)
TEST_F(AtomicOutputTest, FailingWriteIsMachineError) {
  try {
    write_file_atomically("/proc/seqsync-atomic-output-test.json", "x", false);
    ADD_FAILURE() << "wrote into /proc";
  } catch (const MachineError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/proc/seqsync-atomic-output-test.json: cannot write output", 0), 0u)
        << e.what();
  }
  try {
    write_folder_atomically("/proc/seqsync-atomic-output-test", false, [](const fs::path&) {});
    ADD_FAILURE() << "created a folder in /proc";
  } catch (const MachineError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/proc/seqsync-atomic-output-test: cannot create output folder", 0), 0u)
        << e.what();
  }
  EXPECT_FALSE(fs::exists("/proc/seqsync-atomic-output-test"));
}

TEST_F(AtomicOutputTest, FolderAppearsOnlyComplete) {
  const fs::path out = dir_ / "out";
  fs::path seen;
  write_folder_atomically(out, false, [&](const fs::path& tmp) {
    seen = tmp;
    // Filled beside the target (same file system, so the rename is atomic), not in it.
    EXPECT_EQ(tmp.parent_path(), out.parent_path());
    EXPECT_NE(tmp.filename(), out.filename());
    EXPECT_TRUE(fs::is_directory(tmp));
    EXPECT_TRUE(fs::is_empty(tmp));
    EXPECT_FALSE(fs::exists(out));
    write(tmp / "a.txt", "A");
  });
  EXPECT_FALSE(seen.empty());
  EXPECT_EQ(read(out / "a.txt"), "A");
  EXPECT_EQ(listing(out), (std::set<std::string>{"a.txt"}));
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"out"}));
}

TEST_F(AtomicOutputTest, FolderRefusesNonEmptyUnlessForced) {
  const fs::path out = dir_ / "out";
  write_folder_atomically(out, false, [](const fs::path& tmp) { write(tmp / "old.txt", "old"); });
  bool called = false;
  try {
    write_folder_atomically(out, false, [&](const fs::path&) { called = true; });
    ADD_FAILURE() << "replaced without force";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), out.string());
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(e.message().find("--force"), std::string::npos) << e.message();
  }
  EXPECT_FALSE(called);  // refused before any work
  EXPECT_EQ(listing(out), (std::set<std::string>{"old.txt"}));

  // Forced: replaced, not merged.
  write_folder_atomically(out, true, [](const fs::path& tmp) { write(tmp / "new.txt", "new"); });
  EXPECT_EQ(listing(out), (std::set<std::string>{"new.txt"}));
  EXPECT_EQ(read(out / "new.txt"), "new");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"out"}));
}

TEST_F(AtomicOutputTest, FolderAcceptsEmptyExistingFolder) {
  const fs::path out = dir_ / "out";
  fs::create_directory(out);
  write_folder_atomically(out, false, [](const fs::path& tmp) { write(tmp / "a.txt", "A"); });
  EXPECT_EQ(listing(out), (std::set<std::string>{"a.txt"}));
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"out"}));
}

TEST_F(AtomicOutputTest, FolderRefusesExistingFileEvenForced) {
  const fs::path out = dir_ / "out";
  write(out, "a file");
  EXPECT_THROW(write_folder_atomically(out, true, [](const fs::path&) {}), InputError);
  EXPECT_EQ(read(out), "a file");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"out"}));
}

TEST_F(AtomicOutputTest, FailingFillLeavesAbsentTargetAbsent) {
  const fs::path out = dir_ / "out";
  EXPECT_THROW(write_folder_atomically(out, false,
                                       [](const fs::path& tmp) {
                                         write(tmp / "half.txt", "half");
                                         throw std::runtime_error("fill failed");
                                       }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(dir_)) << "temporaries left: " << listing(dir_).size();
}

TEST_F(AtomicOutputTest, FailingFillLeavesOldContentIntact) {
  const fs::path out = dir_ / "out";
  write_folder_atomically(out, false, [](const fs::path& tmp) { write(tmp / "old.txt", "old"); });
  try {
    write_folder_atomically(out, true, [](const fs::path& tmp) {
      write(tmp / "half.txt", "half");
      throw InputError("x.csv", 7, "bad");
    });
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    // The fill's own error, unchanged.
    EXPECT_EQ(e.file(), "x.csv");
    EXPECT_EQ(e.line(), 7);
  }
  EXPECT_EQ(listing(out), (std::set<std::string>{"old.txt"}));
  EXPECT_EQ(read(out / "old.txt"), "old");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"out"}));
}

TEST_F(AtomicOutputTest, FolderCreatesMissingParents) {
  const fs::path out = dir_ / "a" / "b" / "out";
  write_folder_atomically(out, false, [](const fs::path& tmp) { write(tmp / "x", "x"); });
  EXPECT_EQ(read(out / "x"), "x");
  EXPECT_EQ(listing(dir_ / "a" / "b"), (std::set<std::string>{"out"}));
}

// "out/" names the folder "out", as in a shell with tab completion.
// DISABLED: fails; write_folder_atomically derives the temporary sibling from filename(), which
// is empty for a trailing slash, so the temporary lands inside the target and the final rename
// fails with EINVAL (and leaves an empty "out" behind). See the report.
TEST_F(AtomicOutputTest, FolderWithTrailingSlash) {
  const fs::path out = dir_ / "out" / "";
  write_folder_atomically(out, false, [](const fs::path& tmp) { write(tmp / "x", "x"); });
  EXPECT_EQ(read(dir_ / "out" / "x"), "x");
  EXPECT_EQ(listing(dir_ / "out"), (std::set<std::string>{"x"}));
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"out"}));
}

// The folder holds the marker that lets --force replace it later, written after `fill` (which
// starts from an empty folder).
TEST_F(AtomicOutputTest, OutputFolderCarriesTheMarker) {
  const fs::path out = dir_ / "out";
  write_folder_atomically(out, false, [](const fs::path& tmp) { EXPECT_TRUE(fs::is_empty(tmp)); });
  EXPECT_TRUE(fs::is_regular_file(out / kOutputMarker));
  EXPECT_EQ(std::string(kOutputMarker), ".seqsync-output");
  EXPECT_EQ(read(out / kOutputMarker).rfind("written by seqsync ", 0), 0u);
}

// Issue 15, finding 10: --force moved any existing folder aside and removed it (`generate -o ~
// --force` would have removed a home folder). It replaces only folders seqsync wrote.
TEST_F(AtomicOutputTest, ForceReplacesOnlyFoldersSeqsyncWrote) {
  const fs::path mine = dir_ / "mine";
  fs::create_directory(mine);
  write(mine / "notes.txt", "mine");
  bool called = false;
  try {
    write_folder_atomically(mine, true, [&](const fs::path&) { called = true; });
    ADD_FAILURE() << "replaced a folder seqsync did not write";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), mine.string());
    EXPECT_NE(e.message().find("not written by seqsync"), std::string::npos) << e.message();
  }
  EXPECT_FALSE(called);  // refused before any work
  EXPECT_EQ(read(mine / "notes.txt"), "mine");
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"mine"}));
  EXPECT_THROW(check_folder_output(mine, true), InputError);
  EXPECT_NO_THROW(check_folder_output(dir_ / "absent", false));
}

// Issue 15, finding 10: `learn -o /dev/null --force` renamed the model over the device node. A
// FIFO stands in for the device here (tests make no device nodes): refused even with --force, left
// as it was, and never opened (opening a FIFO for writing would block).
TEST_F(AtomicOutputTest, RefusesSpecialFilesEvenForced) {
  const fs::path fifo = dir_ / "model.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const bool force : {false, true}) {
    try {
      write_file_atomically(fifo, "{}", force);
      ADD_FAILURE() << "wrote over a FIFO, force " << force;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), fifo.string());
      if (force) {
        EXPECT_NE(e.message().find("is a FIFO"), std::string::npos) << e.message();
      }
    }
  }
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"model.json"}));
}

// Issue 15, finding 10: two writers of one new output without --force both succeeded in some runs
// (the second silently replaced the first). Exactly one wins now, in 100 of 100 races, for a file
// and for a folder; the loser is told the output exists, and the output is the winner's whole.
TEST_F(AtomicOutputTest, OfTwoConcurrentCreatorsExactlyOneWins) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path file = dir_ / ("m" + std::to_string(attempt) + ".json");
    const fs::path folder = dir_ / ("out" + std::to_string(attempt));
    int file_wins[2] = {0, 0}, folder_wins[2] = {0, 0};
    bool file_refused[2] = {false, false}, folder_refused[2] = {false, false};
    std::vector<std::thread> writers;
    for (int w = 0; w < 2; ++w) {
      writers.emplace_back([&, w]() {
        const std::string content = "writer " + std::to_string(w) + "\n";
        try {
          write_file_atomically(file, content, false);
          file_wins[w] = 1;
        } catch (const InputError& e) {
          file_refused[w] = e.message().find("output exists") != std::string::npos;
        }
        try {
          write_folder_atomically(folder, false, [&](const fs::path& tmp) { write(tmp / "who", content); });
          folder_wins[w] = 1;
        } catch (const InputError& e) {
          folder_refused[w] = e.message().find("exists") != std::string::npos;
        }
      });
    }
    for (auto& t : writers) t.join();
    ASSERT_EQ(file_wins[0] + file_wins[1], 1) << "attempt " << attempt;
    ASSERT_EQ(folder_wins[0] + folder_wins[1], 1) << "attempt " << attempt;
    const int fw = file_wins[0] == 1 ? 0 : 1, dw = folder_wins[0] == 1 ? 0 : 1;
    EXPECT_TRUE(file_refused[1 - fw]) << "attempt " << attempt;
    EXPECT_TRUE(folder_refused[1 - dw]) << "attempt " << attempt;
    EXPECT_EQ(read(file), "writer " + std::to_string(fw) + "\n");
    EXPECT_EQ(read(folder / "who"), "writer " + std::to_string(dw) + "\n");
  }
  // Nothing but the outputs: no temporary sibling of either writer.
  EXPECT_EQ(listing(dir_).size(), 200u);
}

// Issue 15, finding 10: SIGKILL leaves a ".NAME.tmp-PID-N" sibling that nothing removed. The next
// write of the same output removes those of processes that are gone, and no other.
TEST_F(AtomicOutputTest, StaleSiblingsOfDeadProcessesAreRemoved) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);  // reaped: its PID names no process now
  const std::string dead = std::to_string(child), alive = std::to_string(::getpid());
  write(dir_ / (".m.json.tmp-" + dead + "-0"), "half a model");
  fs::create_directories(dir_ / (".out.tmp-" + dead + "-3") / "sub");
  write(dir_ / (".out.tmp-" + dead + "-3") / "sub" / "x.csv", "half");
  write(dir_ / (".m.json.tmp-" + alive + "-99"), "a live writer's");     // this process: left alone
  write(dir_ / (".other.json.tmp-" + dead + "-0"), "another output's");  // another output: left alone
  write_file_atomically(dir_ / "m.json", "model", false);
  write_folder_atomically(dir_ / "out", false, [](const fs::path&) {});
  EXPECT_EQ(listing(dir_),
            (std::set<std::string>{"m.json", "out", ".m.json.tmp-" + alive + "-99", ".other.json.tmp-" + dead + "-0"}));
}

}  // namespace
}  // namespace seqsync
