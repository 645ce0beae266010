// Uncompressed EXR files are written and read by copying whole rows (core/io/exr.cpp) rather than
// through OpenEXR's per-value path. The files written must be the very bytes Imf::OutputFile
// writes, and the pixels read must be those Imf::InputFile reads, for every channel layout the
// row copy takes and every one it leaves to OpenEXR.
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/io/exr.hpp"

namespace {

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "aerial_exr_uncompressed_" + std::to_string(getpid()) + "_" + name;
}

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Values of every kind a float row can hold: ordinary, negative, zero, subnormal, infinite, NaN.
std::vector<float> test_values(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  const float specials[] = {0.0f,
                            -0.0f,
                            std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            65504.0f};
  for (std::size_t i = 0; i < n; i += 7) v[i] = specials[(i / 7) % 6];
  return v;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct ChannelSpec {
  const char* name;
  Imf::PixelType type;
};

// An uncompressed file written by OpenEXR itself: the channels of `specs`, each from its own plane
// of test values (rounded to half for a HALF one; a UINT one holds its own numbers), on data
// window `dw`.
void write_reference(const std::string& path, const Imath::Box2i& dw,
                     const std::vector<ChannelSpec>& specs,
                     std::vector<std::vector<float>>* planes) {
  const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
  Imf::Header header(dw, dw);
  header.compression() = Imf::NO_COMPRESSION;
  Imf::FrameBuffer fb;
  planes->clear();
  for (std::size_t c = 0; c < specs.size(); ++c) planes->push_back(test_values(w * h, 11 + c));
  std::vector<std::vector<unsigned>> uints;
  std::vector<std::vector<Imath::half>> halves;
  uints.reserve(specs.size());  // the slices point into these
  halves.reserve(specs.size());
  for (std::size_t c = 0; c < specs.size(); ++c) {
    header.channels().insert(specs[c].name, Imf::Channel(specs[c].type));
    if (specs[c].type == Imf::UINT) {
      std::vector<unsigned> u(planes->at(c).size());
      for (std::size_t i = 0; i < u.size(); ++i) u[i] = static_cast<unsigned>(i * 2654435761u);
      uints.push_back(std::move(u));
      fb.insert(specs[c].name, Imf::Slice::Make(Imf::UINT, uints.back().data(), dw));
      continue;
    }
    if (specs[c].type == Imf::HALF) {  // OpenEXR writes a channel from a slice of its own type
      std::vector<Imath::half> v(planes->at(c).begin(), planes->at(c).end());
      halves.push_back(std::move(v));
      fb.insert(specs[c].name, Imf::Slice::Make(Imf::HALF, halves.back().data(), dw));
      continue;
    }
    fb.insert(specs[c].name, Imf::Slice::Make(Imf::FLOAT, planes->at(c).data(), dw));
  }
  Imf::OutputFile file(path.c_str(), header, 1);
  file.setFrameBuffer(fb);
  file.writePixels(h);
}

// The pixels of `names` as OpenEXR reads them (FLOAT slices), interleaved.
std::vector<float> read_reference(const std::string& path, const std::vector<std::string>& names) {
  Imf::InputFile file(path.c_str(), 1);
  const Imath::Box2i dw = file.header().dataWindow();
  const std::size_t w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1, n = names.size();
  std::vector<float> px(w * h * n);
  Imf::FrameBuffer fb;
  for (std::size_t c = 0; c < n; ++c)
    fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, px.data() + c, dw, n * sizeof(float),
                                         n * w * sizeof(float)));
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  return px;
}

void expect_read_matches(const std::string& path, const std::vector<std::string>& names,
                         int threads) {
  const aerial::OwnedImage img = aerial::read_exr(path, aerial::kDefaultMaxImagePixels, threads);
  const std::vector<float> want = read_reference(path, names);
  ASSERT_EQ(aerial::channel_count(img.view.format), static_cast<int>(names.size()));
  ASSERT_EQ(img.bytes.size(), want.size() * sizeof(float));
  const float* got = reinterpret_cast<const float*>(img.bytes.data());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < want.size(); ++i) differing += !same_bits(got[i], want[i]);
  EXPECT_EQ(differing, 0u) << path << ", " << threads << " threads";
}

}  // namespace

TEST(ExrUncompressed, WrittenFileIsOpenExrsOwn) {
  for (int channels : {1, 3, 4}) {
    for (int threads : {1, 3}) {
      const int w = 37, h = 23, stride = w * channels + 5;  // rows apart by more than a row
      const std::vector<float> px = test_values(static_cast<std::size_t>(stride) * h, channels);
      const std::string ours = temp_path("ours.exr"), theirs = temp_path("theirs.exr");
      aerial::write_exr_float(ours, w, h, channels, px.data(), stride, aerial::ExrCompression::None,
                              threads);
      Imf::Header header(w, h);
      header.compression() = Imf::NO_COMPRESSION;
      Imf::FrameBuffer fb;
      const char* names[4] = {"R", "G", "B", "A"};
      for (int c = 0; c < channels; ++c) {
        const char* n = channels == 1 ? "Y" : names[c];
        header.channels().insert(n, Imf::Channel(Imf::FLOAT));
        fb.insert(n, Imf::Slice(Imf::FLOAT, (char*)(px.data() + c), channels * sizeof(float),
                                stride * sizeof(float)));
      }
      {
        Imf::OutputFile file(theirs.c_str(), header, 1);
        file.setFrameBuffer(fb);
        file.writePixels(h);
      }
      const std::vector<char> a = file_bytes(ours), b = file_bytes(theirs);
      EXPECT_GT(a.size(), static_cast<std::size_t>(w * h * channels * 4));
      EXPECT_TRUE(a == b) << channels << " channels, " << threads << " threads: " << a.size()
                          << " bytes against OpenEXR's " << b.size();
      std::remove(ours.c_str());
      std::remove(theirs.c_str());
    }
  }
}

TEST(ExrUncompressed, ReadMatchesOpenExr) {
  const Imath::Box2i origin(Imath::V2i(0, 0), Imath::V2i(40, 18));
  const Imath::Box2i shifted(Imath::V2i(-3, 5), Imath::V2i(29, 30));
  struct Case {
    const char* what;
    Imath::Box2i dw;
    std::vector<ChannelSpec> channels;
    std::vector<std::string> read;  // what read_exr takes from the file
  };
  const std::vector<Case> cases = {
      {"RGB float",
       origin,
       {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}},
       {"R", "G", "B"}},
      {"RGBA float, shifted window",
       shifted,
       {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}, {"A", Imf::FLOAT}},
       {"R", "G", "B", "A"}},
      {"RGB float between half and uint channels",
       shifted,
       {{"R", Imf::FLOAT},
        {"G", Imf::FLOAT},
        {"B", Imf::FLOAT},
        {"AA", Imf::HALF},
        {"Z", Imf::HALF},
        {"id", Imf::UINT}},
       {"R", "G", "B"}},
      // by name (exr.hpp): Z before Y, and a file's one channel whatever its name
      {"Z float after a Y channel", origin, {{"Y", Imf::FLOAT}, {"Z", Imf::FLOAT}}, {"Z"}},
      {"Z float after a half channel", origin, {{"Z", Imf::FLOAT}, {"a", Imf::HALF}}, {"Z"}},
      {"one float channel named depth", origin, {{"depth", Imf::FLOAT}}, {"depth"}},
      {"RGB half (OpenEXR converts)",
       origin,
       {{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::HALF}},
       {"R", "G", "B"}},
      {"RGBA with a half alpha (OpenEXR converts)",
       origin,
       {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}, {"A", Imf::HALF}},
       {"R", "G", "B", "A"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string path = temp_path("read.exr");
    std::vector<std::vector<float>> planes;
    write_reference(path, c.dw, c.channels, &planes);
    for (int threads : {1, 2, 5}) expect_read_matches(path, c.read, threads);
    std::remove(path.c_str());
  }
}

TEST(ExrUncompressed, WriteThenReadIsExact) {
  const int w = 64, h = 31;
  for (int channels : {1, 3, 4}) {
    const std::vector<float> px = test_values(static_cast<std::size_t>(w) * h * channels, 3);
    const std::string path = temp_path("round.exr");
    aerial::write_exr_float(path, w, h, channels, px.data(), static_cast<std::size_t>(w) * channels,
                            aerial::ExrCompression::None, 2);
    const aerial::OwnedImage img = aerial::read_exr(path, aerial::kDefaultMaxImagePixels, 2);
    ASSERT_EQ(img.bytes.size(), px.size() * sizeof(float));
    const float* got = reinterpret_cast<const float*>(img.bytes.data());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < px.size(); ++i) differing += !same_bits(got[i], px[i]);
    EXPECT_EQ(differing, 0u) << channels << " channels";
    std::remove(path.c_str());
  }
}

// A file cut inside its line blocks, and one whose line block names the wrong line, are parse
// errors naming the path, whichever thread meets them.
TEST(ExrUncompressed, DamagedLineBlocksAreParseErrors) {
  const int w = 50, h = 40;
  const std::vector<float> px = test_values(static_cast<std::size_t>(w) * h * 3, 5);
  const std::string path = temp_path("damaged.exr"), cut = temp_path("cut.exr");
  aerial::write_exr_float(path, w, h, 3, px.data(), static_cast<std::size_t>(w) * 3,
                          aerial::ExrCompression::None, 1);
  const std::vector<char> bytes = file_bytes(path);
  const std::size_t block = 8 + static_cast<std::size_t>(w) * 3 * 4;
  const std::size_t first_block = bytes.size() - block * h;
  auto expect_parse_error = [&](const std::vector<char>& damaged, const char* what) {
    {
      std::ofstream f(cut, std::ios::binary | std::ios::trunc);
      f.write(damaged.data(), static_cast<std::streamsize>(damaged.size()));
    }
    for (int threads : {1, 2}) {
      try {
        aerial::read_exr(cut, aerial::kDefaultMaxImagePixels, threads);
        ADD_FAILURE() << what << ": read without an error";
      } catch (const aerial::Error& e) {
        EXPECT_EQ(e.kind(), aerial::ErrorKind::Parse) << what << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
      }
    }
  };
  // cut in the last line block
  expect_parse_error(std::vector<char>(bytes.begin(), bytes.end() - block / 2), "cut short");
  // line 30's block says it holds line 7
  std::vector<char> wrong_y = bytes;
  const std::int32_t seven = 7;
  std::memcpy(wrong_y.data() + first_block + 30 * block, &seven, 4);
  expect_parse_error(wrong_y, "wrong y");
  // line 12's block says it holds fewer bytes than an uncompressed line
  std::vector<char> short_block = bytes;
  const std::int32_t fewer = static_cast<std::int32_t>(block - 8 - 4);
  std::memcpy(short_block.data() + first_block + 12 * block + 4, &fewer, 4);
  expect_parse_error(short_block, "short block");
  std::remove(path.c_str());
  std::remove(cut.c_str());
}
