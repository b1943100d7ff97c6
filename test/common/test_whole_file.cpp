#include "common/whole_file.h"

#include "support/fifo.h"
#include "support/temporary_directory.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <unistd.h>

using namespace pcl::symmatch;
namespace test = pcl::symmatch::test;

namespace {

class WholeFileTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    ASSERT_FALSE (directory_.path ().empty ());
  }

  std::string
  path (const std::string& name) const
  {
    return directory_.path () + "/" + name;
  }

  void
  write (const std::string& name, const std::string& bytes) const
  {
    std::ofstream (path (name), std::ios::binary) << bytes;
  }

  test::TemporaryDirectory directory_{"test_whole_file"};
};

TEST_F (WholeFileTest, ReadsARegularFileWhole)
{
  // Larger than one read and with every byte value, a zero among them.
  std::string bytes;
  for (int i = 0; i < 200000; ++i)
    bytes.push_back (static_cast<char> ((i * 7) % 256));
  write ("file.bin", bytes);
  std::string read = "previous", error;
  ASSERT_TRUE (readWholeFile (path ("file.bin"), read, error)) << error;
  EXPECT_EQ (bytes, read);
  MappedFile mapped;
  ASSERT_TRUE (mapped.open (path ("file.bin"), error)) << error;
  EXPECT_EQ (bytes, std::string (mapped.data (), mapped.size ()));
  // Opened again on another file, it maps that one.
  write ("other.bin", "xyz");
  ASSERT_TRUE (mapped.open (path ("other.bin"), error)) << error;
  EXPECT_EQ ("xyz", std::string (mapped.data (), mapped.size ()));
}

TEST_F (WholeFileTest, AnEmptyFileIsReadAsNoBytes)
{
  write ("empty", "");
  std::string read = "previous", error;
  ASSERT_TRUE (readWholeFile (path ("empty"), read, error)) << error;
  EXPECT_TRUE (read.empty ());
  MappedFile mapped;
  ASSERT_TRUE (mapped.open (path ("empty"), error)) << error;
  EXPECT_EQ (mapped.size (), 0u);
  EXPECT_NE (mapped.data (), nullptr);
}

TEST_F (WholeFileTest, AMissingFileCannotBeOpened)
{
  std::string read, error;
  EXPECT_FALSE (readWholeFile (path ("missing"), read, error));
  EXPECT_EQ ("cannot open: No such file or directory", error);
  EXPECT_EQ (-1, openRegularFile (path ("missing"), error));
  EXPECT_EQ ("cannot open: No such file or directory", error);
  MappedFile mapped;
  EXPECT_FALSE (mapped.open (path ("missing"), error));
  EXPECT_EQ ("cannot open: No such file or directory", error);
}

TEST_F (WholeFileTest, ADirectoryIsRefused)
{
  std::string read, error;
  EXPECT_FALSE (readWholeFile (directory_.path (), read, error));
  EXPECT_EQ ("cannot read: not a regular file", error);
  EXPECT_EQ (-1, openRegularFile (directory_.path (), error));
  MappedFile mapped;
  EXPECT_FALSE (mapped.open (directory_.path (), error));
  EXPECT_EQ ("cannot read: not a regular file", error);
}

TEST_F (WholeFileTest, AFifoIsRefusedWithoutWaitingForAWriter)
{
  ASSERT_TRUE (test::makeFifo (path ("fifo")));
  std::string read, error;
  bool read_ok = true;
  int fd = 0;
  EXPECT_TRUE (test::returnsWithoutAWriter (path ("fifo"), [&] {
    read_ok = readWholeFile (path ("fifo"), read, error);
    fd = openRegularFile (path ("fifo"), error);
    MappedFile mapped;
    read_ok = mapped.open (path ("fifo"), error) || read_ok;
  }));
  EXPECT_FALSE (read_ok);
  EXPECT_EQ (-1, fd);
  EXPECT_EQ ("cannot read: not a regular file", error);
}

TEST_F (WholeFileTest, ARegularFileOpensForReading)
{
  write ("file", "abc");
  std::string error;
  const int fd = openRegularFile (path ("file"), error);
  ASSERT_GE (fd, 0) << error;
  char bytes[4] = {};
  EXPECT_EQ (3, ::read (fd, bytes, sizeof bytes));
  EXPECT_STREQ ("abc", bytes);
  ::close (fd);
}

}  // namespace
