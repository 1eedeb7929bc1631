// writeFileAtomic: the target holds the old or the complete new content, never a mix, and no
// temporary file outlives a call, whether the write succeeds, fails in the producer or fails in
// the file system.
#include <penumbra/bake/atomic_file.h>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

namespace {

namespace fs = std::filesystem;
using penumbra::bake::AtomicFileSink;
using penumbra::bake::writeFileAtomic;
using penumbra::core::ErrorClass;
using penumbra::core::Status;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("penumbra_atomic_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string read(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }
  static void put(const std::string& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
  }
  // Every file name in the directory.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesNewFileAndLeavesNoTemp) {
  const std::string content = std::string("hello\0world", 11);
  ASSERT_TRUE(writeFileAtomic(path("out.json"), content).isOk());
  EXPECT_EQ(read(path("out.json")), content);
  EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

TEST_F(AtomicFile, ReplacesExistingFileKeepingItsMode) {
  put(path("out.csv"), "old content that is longer than the new one");
  ::chmod(path("out.csv").c_str(), 0640);
  ASSERT_TRUE(writeFileAtomic(path("out.csv"), "new").isOk());
  EXPECT_EQ(read(path("out.csv")), "new");
  struct stat st {};
  ASSERT_EQ(::stat(path("out.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFile, RelativePathWritesIntoTheCurrentDirectory) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  const Status s = writeFileAtomic("rel.txt", "x");
  fs::current_path(cwd);
  ASSERT_TRUE(s.isOk()) << s.message();
  EXPECT_EQ(read(path("rel.txt")), "x");
  EXPECT_EQ(entries(), std::vector<std::string>{"rel.txt"});
}

TEST_F(AtomicFile, ProducerAbortingMidwayKeepsOldFile) {
  put(path("pack.pnb"), "OLD");
  const Status s = writeFileAtomic(path("pack.pnb"), [](AtomicFileSink& sink) {
    const std::string block(3 << 20, 'n');  // more than the sink's buffer: bytes reach the disk
    Status w = sink.write(block);
    if (!w) return w;
    EXPECT_EQ(sink.size(), block.size());
    return Status::io("simulated failure halfway");
  });
  EXPECT_EQ(s.errorClass(), ErrorClass::kIo);
  EXPECT_EQ(s.message(), "simulated failure halfway");
  EXPECT_EQ(read(path("pack.pnb")), "OLD");
  EXPECT_EQ(entries(), std::vector<std::string>{"pack.pnb"});
}

TEST_F(AtomicFile, ProducerThrowingKeepsOldFile) {
  put(path("a.png"), "OLD");
  const Status s = writeFileAtomic(path("a.png"), [](AtomicFileSink& sink) -> Status {
    sink.write("partial");
    throw std::runtime_error("encoder exploded");
  });
  EXPECT_EQ(s.errorClass(), ErrorClass::kInternal);
  EXPECT_NE(s.message().find("encoder exploded"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("a.png"), std::string::npos) << s.message();
  EXPECT_EQ(read(path("a.png")), "OLD");
  EXPECT_EQ(entries(), std::vector<std::string>{"a.png"});
}

TEST_F(AtomicFile, DirectoryTargetIsRefusedBeforeWriting) {
  fs::create_directories(dir_ / "target" / "inside");
  const Status s = writeFileAtomic(path("target"), "data");
  EXPECT_EQ(s.errorClass(), ErrorClass::kIo);
  EXPECT_NE(s.message().find(path("target")), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("names a directory"), std::string::npos) << s.message();
  EXPECT_TRUE(fs::is_directory(dir_ / "target" / "inside"));
  EXPECT_EQ(entries(), std::vector<std::string>{"target"});
}

TEST_F(AtomicFile, SymlinkIsFollowedAndKept) {
  put(path("real.json"), "old");
  fs::create_symlink("real.json", dir_ / "link.json");
  ASSERT_TRUE(writeFileAtomic(path("link.json"), "new").isOk());
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_EQ(read(path("real.json")), "new");
  EXPECT_EQ(entries(), (std::vector<std::string>{"link.json", "real.json"}));
}

// A copy of /dev/full at the target used to be renamed over (a JSON file, exit 0); the device is
// written in place and the full disk is an I/O error.
TEST_F(AtomicFile, DeviceNodeIsWrittenInPlaceAndAFullDeviceFails) {
  if (::mknod(path("full").c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "cannot create a device node here (needs CAP_MKNOD)";
  const Status s = writeFileAtomic(path("full"), std::string(1 << 16, 'x'));
  EXPECT_EQ(s.errorClass(), ErrorClass::kIo) << s.message();
  EXPECT_NE(s.message().find("No space left on device"), std::string::npos) << s.message();
  struct stat st {};
  ASSERT_EQ(::stat(path("full").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced";
  EXPECT_EQ(entries(), std::vector<std::string>{"full"});
}

TEST_F(AtomicFile, FifoIsWrittenInPlace) {
  ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read(path("pipe")); });
  const Status s = writeFileAtomic(path("pipe"), "through the pipe");
  reader.join();
  EXPECT_TRUE(s.isOk()) << s.message();
  EXPECT_EQ(got, "through the pipe");
  struct stat st {};
  ASSERT_EQ(::lstat(path("pipe").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

// -o /dev/stdout (a link into /proc/self/fd) as root replaced the system's /dev/stdout link.
TEST_F(AtomicFile, LinkIntoProcIsWrittenThroughNotReplaced) {
  put(path("real.txt"), "");
  const int fd = ::open(path("real.txt").c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  fs::create_symlink("/proc/self/fd/" + std::to_string(fd), dir_ / "stdout");
  const Status s = writeFileAtomic(path("stdout"), "via the descriptor");
  ::close(fd);
  EXPECT_TRUE(s.isOk()) << s.message();
  EXPECT_TRUE(fs::is_symlink(dir_ / "stdout"));
  EXPECT_EQ(read(path("real.txt")), "via the descriptor");
  EXPECT_EQ(entries(), (std::vector<std::string>{"real.txt", "stdout"}));
}

TEST_F(AtomicFile, MissingDirectoryIsAnIoErrorNamingThePath) {
  const std::string p = path("no/such/dir/out.json");
  const Status s = writeFileAtomic(p, "x");
  EXPECT_EQ(s.errorClass(), ErrorClass::kIo);
  EXPECT_NE(s.message().find(p), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("No such file or directory"), std::string::npos) << s.message();
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, ReadOnlyDirectoryKeepsOldFile) {
  put(path("keep.json"), "OLD");
  ::chmod(path("keep.json").c_str(), 0644);
  ::chmod(dir_.c_str(), 0555);
  const std::string target = path("keep.json");
  // As root the permission bits do not bind: drop to "nobody" in a child so the directory really
  // is read-only for the writer.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(10);
    if (::access(dir_.c_str(), W_OK) == 0) ::_exit(11);  // still writable: the test is void
    const Status st = writeFileAtomic(target, "NEW");
    if (st.isOk()) ::_exit(12);
    if (st.errorClass() != ErrorClass::kIo) ::_exit(13);
    if (st.message().find(target) == std::string::npos) ::_exit(14);
    if (st.message().find("Permission denied") == std::string::npos) ::_exit(15);
    ::_exit(0);
  }
  int wstatus = 0;
  ASSERT_EQ(::waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus));
  EXPECT_EQ(WEXITSTATUS(wstatus), 0) << "child failed at check " << WEXITSTATUS(wstatus);
  EXPECT_EQ(read(target), "OLD");
  EXPECT_EQ(entries(), std::vector<std::string>{"keep.json"});
}

TEST_F(AtomicFile, StreamingManyPiecesIsExact) {
  std::string expected;
  const Status s = writeFileAtomic(path("big.bin"), [&](AtomicFileSink& sink) {
    for (int i = 0; i < 2000; ++i) {
      std::string piece(static_cast<std::size_t>((i * 7919) % 5000),
                        static_cast<char>('a' + i % 26));
      if (i % 500 == 0) piece.assign(1 << 20, static_cast<char>(i));  // exactly the buffer size
      expected += piece;
      if (Status w = sink.write(piece); !w) return w;
    }
    return Status::ok();
  });
  ASSERT_TRUE(s.isOk()) << s.message();
  EXPECT_EQ(read(path("big.bin")), expected);
}

TEST_F(AtomicFile, ConcurrentWritersNeverMix) {
  // Each writer's content is distinguishable; the survivor must be one of them, whole.
  std::vector<std::string> contents;
  for (int t = 0; t < 4; ++t)
    contents.push_back(std::string(200000 + t, static_cast<char>('A' + t)));
  std::vector<std::thread> threads;
  std::vector<Status> results(4);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) results[t] = writeFileAtomic(path("shared.bin"), contents[t]);
    });
  }
  for (auto& th : threads) th.join();
  for (const Status& r : results) EXPECT_TRUE(r.isOk()) << r.message();
  const std::string got = read(path("shared.bin"));
  EXPECT_NE(std::find(contents.begin(), contents.end(), got), contents.end()) << got.size();
  EXPECT_EQ(entries(), std::vector<std::string>{"shared.bin"});
}

TEST_F(AtomicFile, EmptyPathAndDirectoryNames) {
  EXPECT_EQ(writeFileAtomic("", "x").errorClass(), ErrorClass::kIo);
  EXPECT_EQ(writeFileAtomic(path(""), "x").errorClass(), ErrorClass::kIo);
  EXPECT_EQ(writeFileAtomic(path(".."), "x").errorClass(), ErrorClass::kIo);
  EXPECT_TRUE(entries().empty());
}

}  // namespace
