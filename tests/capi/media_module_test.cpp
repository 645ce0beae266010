// A media component is checked, not trusted. libaerial loads the stub module
// tests/media/media_stub.c (AERIAL_MEDIA_MODULE) and makes it misbehave ($AERIAL_TEST_STUB): a NULL
// function in its table, a wrong version or table size, a description without a NUL, frames of 1,
// 2 or 4 channels, of zero or absurd size, without pixels, camera ids without a NUL, a camera count
// of 2e9, an error message without a NUL. Each gets a status and a message naming what the module
// got wrong, never a crash. A truncated or foreign file is refused before dlopen, and a load that
// failed (the file was not there yet) is tried again on the next use.
//
// Each test sets the environment before libaerial's first use of the component; ctest runs each
// in a process of its own. Run as one process, the tests whose module is refused come first (a
// refused module is never kept), then those of a module that loads (kept for the process; the
// stub reads its mode at each call); the two tests of a load that fails first and then succeeds
// need a process in which no module has loaded yet, and skip otherwise.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "aerial/aerial.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define AERIAL_MEDIA_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define AERIAL_MEDIA_TEST_SANITIZED 1
#endif

namespace {

const char* const kStub = AERIAL_TEST_MEDIA_STUB;
// The size of aerial_media_error's message (core/io/media_api.h), which a module fills.
using aerial_media_error_message_bytes = char[1024];

std::string read_all(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_all(const std::string& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << bytes;
}

struct TempDir {
  std::string path;
  TempDir() {
    char t[] = "/tmp/aerial_media_module_XXXXXX";
    path = mkdtemp(t);
  }
  ~TempDir() {
    for (const char* n : {"module.so", "later.so", "clip.avi"})
      std::remove((path + "/" + n).c_str());
    rmdir(path.c_str());
  }
  std::string file(const char* n) const { return path + "/" + n; }
};

// Set once a module has loaded in this process (it is then kept).
bool g_module_loaded = false;

void use_module(const std::string& path, const char* mode) {
  setenv("AERIAL_MEDIA_MODULE", path.c_str(), 1);
  setenv("AERIAL_TEST_STUB", mode, 1);
}

// aerial_video_open of an existing (dummy) file: the stub does not read it.
aerial_status open_video(const TempDir& d, aerial_video** v) {
  write_all(d.file("clip.avi"), "stub video");
  return aerial_video_open(nullptr, d.file("clip.avi").c_str(), v);
}

// The module is refused at load: every call that needs it is AERIAL_ERROR_UNSUPPORTED, the
// message names the component and `why`.
void expect_refused(const char* why) {
  TempDir d;
  aerial_video* v = nullptr;
  EXPECT_EQ(open_video(d, &v), AERIAL_ERROR_UNSUPPORTED);
  const std::string m = aerial_last_error();
  EXPECT_NE(m.find("media component"), std::string::npos) << m;
  EXPECT_NE(m.find(why), std::string::npos) << m;
  EXPECT_EQ(v, nullptr);
  int64_t count = -1;
  EXPECT_EQ(aerial_capture_camera_count(&count), AERIAL_ERROR_UNSUPPORTED);
  EXPECT_EQ(aerial_capture_available(), 0);
}

// --- refused at load --------------------------------------------------------------------------

TEST(MediaModule, EachNullFunctionInTheTableIsRefused) {
  for (const char* f : {"video_open", "video_read", "video_close", "capture_available",
                        "capture_camera_count", "capture_camera_id", "capture_frame", "release"}) {
    SCOPED_TRACE(f);
    use_module(kStub, ("null-" + std::string(f)).c_str());
    expect_refused((std::string("function ") + f + " is NULL").c_str());
  }
}

TEST(MediaModule, AnotherVersionOrASmallTableIsRefused) {
  use_module(kStub, "version");
  expect_refused("interface version 99");
  use_module(kStub, "small-table");
  expect_refused("table is 8 bytes");
}

TEST(MediaModule, ADescriptionWithoutANulIsRefused) {
  use_module(kStub, "long-description");
  expect_refused("description is missing or longer than");
}

TEST(MediaModule, ATruncatedModuleIsRefusedBeforeDlopen) {
  TempDir d;
  const std::string whole = read_all(kStub);
  ASSERT_GT(whole.size(), 4096u);
  for (const std::size_t keep : {whole.size() / 2, whole.size() - 1, std::size_t{64}}) {
    SCOPED_TRACE(keep);
    write_all(d.file("module.so"), whole.substr(0, keep));
    use_module(d.file("module.so"), "ok");
    expect_refused("truncated");
  }
}

TEST(MediaModule, AForeignFileIsRefusedBeforeDlopen) {
  TempDir d;
  const std::string whole = read_all(kStub);
  ASSERT_GT(whole.size(), 64u);
  use_module(d.file("module.so"), "ok");
  write_all(d.file("module.so"), "#!/bin/sh\necho not a library\n");
  expect_refused("not an ELF file");
  std::string other_class = whole;
  other_class[4] = 1;  // EI_CLASS: ELFCLASS32
  write_all(d.file("module.so"), other_class);
  expect_refused("another class");
  std::string other_machine = whole;
  other_machine[18] = static_cast<char>(other_machine[18] ^ 0x5A);  // e_machine, low byte
  write_all(d.file("module.so"), other_machine);
  expect_refused("another machine");
  std::string executable = whole;
  executable[16] = 2;  // e_type: ET_EXEC
  executable[17] = 0;
  write_all(d.file("module.so"), executable);
  expect_refused("not a shared object");
}

// --- a module that appears later ---------------------------------------------------------------

TEST(MediaModule, AFailedLoadIsTriedAgainAndItsMessageSaysWhatFailed) {
  if (g_module_loaded) GTEST_SKIP() << "a module loaded earlier in this process (run it alone)";
  g_module_loaded = true;
  TempDir d;
  use_module(d.file("later.so"), "ok");
  int64_t count = -1;
  EXPECT_EQ(aerial_capture_camera_count(&count), AERIAL_ERROR_UNSUPPORTED);
  const std::string m = aerial_last_error();
  EXPECT_NE(m.find("later.so"), std::string::npos) << m;
  EXPECT_NE(m.find("No such file"), std::string::npos) << m;
  write_all(d.file("later.so"), read_all(kStub));
  ASSERT_EQ(aerial_capture_camera_count(&count), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(count, 1);
}

TEST(MediaModule, ALoadThatRanOutOfFileDescriptorsIsTriedAgain) {
#ifdef AERIAL_MEDIA_TEST_SANITIZED
  GTEST_SKIP() << "the sanitizer runtimes open descriptors themselves (UBSan's memory probe is a "
                  "pipe): with none left they report errors of their own";
#endif
  if (g_module_loaded) GTEST_SKIP() << "a module loaded earlier in this process (run it alone)";
  g_module_loaded = true;
  use_module(kStub, "ok");
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &old), 0);
  // the lowest free descriptor becomes the limit: the next open fails with EMFILE
  const int probe = dup(0);
  ASSERT_GE(probe, 0);
  close(probe);
  rlimit tight = old;
  tight.rlim_cur = static_cast<rlim_t>(probe);
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &tight), 0);
  int64_t count = -1;
  const aerial_status first = aerial_capture_camera_count(&count);
  const std::string m = aerial_last_error();
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &old), 0);
  EXPECT_EQ(first, AERIAL_ERROR_UNSUPPORTED);
  EXPECT_NE(m.find("Too many open files"), std::string::npos) << m;
  EXPECT_NE(m.find("tried again on the next use"), std::string::npos) << m;
  ASSERT_EQ(aerial_capture_camera_count(&count), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(count, 1);
}

// --- loaded, then misbehaving at a call ---------------------------------------------------------

// A video frame (after open) and a capture frame both get AERIAL_ERROR_IO and a message holding
// `why`; no image comes back.
void expect_bad_frames(const char* mode, const char* why) {
  TempDir d;
  use_module(kStub, "ok");
  aerial_video* v = nullptr;
  ASSERT_EQ(open_video(d, &v), AERIAL_OK) << aerial_last_error();
  setenv("AERIAL_TEST_STUB", mode, 1);
  aerial_image* img = nullptr;
  int32_t has = -1;
  EXPECT_EQ(aerial_video_read(v, &img, &has), AERIAL_ERROR_IO);
  std::string m = aerial_last_error();
  EXPECT_NE(m.find("media component returned"), std::string::npos) << m;
  EXPECT_NE(m.find(why), std::string::npos) << m;
  EXPECT_EQ(img, nullptr);
  EXPECT_EQ(has, 0);
  aerial_video_destroy(v);
  EXPECT_EQ(aerial_capture_frame(0, 100, &img), AERIAL_ERROR_IO);
  m = aerial_last_error();
  EXPECT_NE(m.find("camera 0"), std::string::npos) << m;
  EXPECT_NE(m.find(why), std::string::npos) << m;
  EXPECT_EQ(img, nullptr);
}

TEST(MediaModule, ASaneStubGivesItsFrames) {
  TempDir d;
  use_module(kStub, "ok");
  aerial_video* v = nullptr;
  ASSERT_EQ(open_video(d, &v), AERIAL_OK) << aerial_last_error();
  int frames = 0;
  for (;;) {
    aerial_image* img = nullptr;
    int32_t has = 0;
    ASSERT_EQ(aerial_video_read(v, &img, &has), AERIAL_OK) << aerial_last_error();
    if (!has) break;
    aerial_image_view view;
    ASSERT_EQ(aerial_image_borrow(img, &view), AERIAL_OK);
    EXPECT_EQ(view.width, 4);
    EXPECT_EQ(view.height, 4);
    aerial_image_destroy(img);
    ++frames;
  }
  EXPECT_EQ(frames, 2);
  aerial_video_destroy(v);
  char id[64];
  ASSERT_EQ(aerial_capture_camera_id(0, id, sizeof id), AERIAL_OK) << aerial_last_error();
  EXPECT_STREQ(id, "stub-camera-0");
}

TEST(MediaModule, FramesOfOneTwoOrFourChannelsAreRefused) {
  for (const char* m : {"channels-1", "channels-2", "channels-4"}) {
    SCOPED_TRACE(m);
    expect_bad_frames(m, "channel(s) (3 expected)");
  }
}

TEST(MediaModule, FramesOfImpossibleSizeOrWithoutPixelsAreRefused) {
  expect_bad_frames("zero-width", "a frame of 0 x 4 pixels");
  expect_bad_frames("huge-side", "a frame of 1048576 x 4 pixels");
  expect_bad_frames("no-pixels", "no pixels");
  expect_bad_frames("bgr-7", "channel order 7");
}

TEST(MediaModule, AVideoOpenedWithoutAHandleIsRefused) {
  TempDir d;
  use_module(kStub, "no-handle");
  aerial_video* v = nullptr;
  EXPECT_EQ(open_video(d, &v), AERIAL_ERROR_IO);
  EXPECT_NE(std::string(aerial_last_error()).find("returned no handle"), std::string::npos)
      << aerial_last_error();
  EXPECT_EQ(v, nullptr);
}

TEST(MediaModule, ACameraIdWithoutANulIsRefused) {
  use_module(kStub, "id-no-nul");
  char id[64];
  EXPECT_EQ(aerial_capture_camera_id(0, id, sizeof id), AERIAL_ERROR_IO);
  EXPECT_NE(std::string(aerial_last_error()).find("not NUL-terminated"), std::string::npos)
      << aerial_last_error();
}

TEST(MediaModule, ACameraCountOutOfBoundsIsRefused) {
  int64_t count = -1;
  use_module(kStub, "camera-count-huge");
  EXPECT_EQ(aerial_capture_camera_count(&count), AERIAL_ERROR_IO);
  EXPECT_NE(std::string(aerial_last_error()).find("reports 2000000000 cameras"), std::string::npos)
      << aerial_last_error();
  use_module(kStub, "camera-count-negative");
  EXPECT_EQ(aerial_capture_camera_count(&count), AERIAL_ERROR_IO);
  EXPECT_NE(std::string(aerial_last_error()).find("reports -1 cameras"), std::string::npos)
      << aerial_last_error();
}

TEST(MediaModule, AnErrorMessageWithoutANulIsCutAtItsBuffer) {
  TempDir d;
  use_module(kStub, "ok");
  aerial_video* v = nullptr;
  ASSERT_EQ(open_video(d, &v), AERIAL_OK) << aerial_last_error();
  setenv("AERIAL_TEST_STUB", "error-no-nul", 1);
  aerial_image* img = nullptr;
  int32_t has = 0;
  EXPECT_EQ(aerial_video_read(v, &img, &has), AERIAL_ERROR_PARSE);
  const std::string m = aerial_last_error();
  // the longest run of 'e': the module's text, at most its 1024-byte buffer less the NUL
  std::size_t run = 0, longest = 0;
  for (const char c : m) longest = std::max(longest, run = c == 'e' ? run + 1 : 0);
  EXPECT_GE(longest, 1000u) << m;
  EXPECT_LE(longest, sizeof(aerial_media_error_message_bytes) - 1) << m;
  aerial_video_destroy(v);
}

// --- what a video source names ------------------------------------------------------------------

// A source that names an existing file is that file, even when its name holds glob characters:
// 'clip[1].avi' opens clip[1].avi (a video: the stub gives 25 fps), not the image sequence of
// clip1.avi that the pattern would match. A source that names no file is a pattern.
TEST(VideoSource, AnExistingFileNamedLikeAPatternIsTakenLiterally) {
  use_module(kStub, "ok");
  char t[] = "/tmp/aerial_video_source_XXXXXX";
  const std::string dir = mkdtemp(t);
  const std::string literal = dir + "/clip[1].avi", matched = dir + "/clip1.png";
  write_all(literal, "stub video");
  unsigned char px[4 * 4 * 3] = {};
  aerial_image_view img{px, 4, 4, 12, AERIAL_PIXEL_FORMAT_RGB8, AERIAL_TRANSFER_FUNCTION_SRGB};
  ASSERT_EQ(aerial_image_save(matched.c_str(), &img, nullptr), AERIAL_OK) << aerial_last_error();
  std::rename(matched.c_str(), (dir + "/clip1.avi").c_str());
  aerial_video* v = nullptr;
  ASSERT_EQ(aerial_video_open(nullptr, literal.c_str(), &v), AERIAL_OK) << aerial_last_error();
  double fps = 0;
  ASSERT_EQ(aerial_video_fps(v, &fps), AERIAL_OK);
  EXPECT_EQ(fps, 25.0) << "'clip[1].avi' was read as a pattern (an image sequence has no fps)";
  aerial_video_destroy(v);
  // no file of that name: a pattern, matching clip1.png as an image sequence
  std::remove(literal.c_str());
  std::rename((dir + "/clip1.avi").c_str(), matched.c_str());
  const std::string pattern = dir + "/clip[1].png";
  ASSERT_EQ(aerial_video_open(nullptr, pattern.c_str(), &v), AERIAL_OK) << aerial_last_error();
  ASSERT_EQ(aerial_video_fps(v, &fps), AERIAL_OK);
  EXPECT_EQ(fps, 0.0);
  aerial_image* frame = nullptr;
  int32_t has = 0;
  ASSERT_EQ(aerial_video_read(v, &frame, &has), AERIAL_OK) << aerial_last_error();
  EXPECT_EQ(has, 1);
  aerial_image_destroy(frame);
  aerial_video_destroy(v);
  std::remove(matched.c_str());
  rmdir(dir.c_str());
}

}  // namespace
