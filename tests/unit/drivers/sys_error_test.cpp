// Tests of errnoText / errnoName and UniqueFd.
#include "drivers/sys_error.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>

#include "drivers/unique_fd.hpp"

namespace ssl::drivers {
namespace {

TEST(ErrnoText, NamesAndDescribesKnownValues) {
  EXPECT_EQ(errnoText(ENODEV), "ENODEV (No such device)");
  EXPECT_EQ(errnoText(ENOBUFS), "ENOBUFS (No buffer space available)");
  EXPECT_STREQ(errnoName(EINVAL), "EINVAL");
}

TEST(ErrnoText, UnknownValueIsANumber) {
  EXPECT_EQ(errnoText(4242), "errno 4242");
  EXPECT_EQ(errnoName(4242), nullptr);
}

TEST(RetryOnEintr, RetriesOnlyEintr) {
  int calls = 0;
  const int r = retryOnEintr([&] {
    ++calls;
    errno = calls < 3 ? EINTR : EIO;
    return -1;
  });
  EXPECT_EQ(r, -1);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(errno, EIO);
}

bool isOpen(int fd) { return ::fcntl(fd, F_GETFD) != -1; }

TEST(UniqueFd, ClosesOnDestructionAndResetButNotAfterRelease) {
  int raw = -1;
  {
    UniqueFd fd(::open("/dev/null", O_RDONLY | O_CLOEXEC));
    ASSERT_TRUE(fd.valid());
    raw = fd.get();
    EXPECT_TRUE(isOpen(raw));
  }
  EXPECT_FALSE(isOpen(raw));

  UniqueFd a(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  raw = a.get();
  UniqueFd b(std::move(a));
  EXPECT_FALSE(a.valid());  // NOLINT(bugprone-use-after-move): moved-from state is specified
  EXPECT_EQ(b.get(), raw);
  b.reset();
  EXPECT_FALSE(isOpen(raw));

  UniqueFd c(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  const int kept = c.release();
  EXPECT_FALSE(c.valid());
  EXPECT_TRUE(isOpen(kept));
  ::close(kept);
}

}  // namespace
}  // namespace ssl::drivers
