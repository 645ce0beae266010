// write_file_replace fsyncs the file and its directory only when AERIAL_FSYNC=1 asks for
// power-loss durability (file_write.hpp); either way the target is replaced whole.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "core/common/work_counters.hpp"
#include "core/io/file_write.hpp"

namespace {

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// The fsync calls one write of `text` to `path` makes, with AERIAL_FSYNC set to `value` (nullptr:
// unset).
long long syncs_of_one_write(const std::string& path, const char* value, const std::string& text) {
  if (value)
    setenv("AERIAL_FSYNC", value, 1);
  else
    unsetenv("AERIAL_FSYNC");
  const long long before = aerial::work_counters().file_syncs.load();
  aerial::write_file_replace(path, text.data(), text.size());
  unsetenv("AERIAL_FSYNC");
  EXPECT_EQ(read_all(path), text);
  return aerial::work_counters().file_syncs.load() - before;
}

}  // namespace

TEST(FileWriteSync, OnlyAskedForDurabilitySyncs) {
  const std::string path =
      testing::TempDir() + "aerial_file_write_sync_" + std::to_string(getpid()) + ".bin";
  EXPECT_EQ(syncs_of_one_write(path, nullptr, "first"), 0);
  EXPECT_EQ(syncs_of_one_write(path, "0", "second"), 0);
  EXPECT_EQ(syncs_of_one_write(path, "yes", "third"), 0);          // only "1" asks
  EXPECT_EQ(syncs_of_one_write(path, "1", "fourth, durable"), 2);  // the file, its directory
  std::remove(path.c_str());
}
