// Driver for the fuzz targets when libFuzzer is not available (gcc builds, CI): runs the seed
// corpus, then a fixed number of deterministic mutations of it (byte flips, inserts, deletions,
// splices, special numbers). With clang and -DAERIAL_BUILD_FUZZ=ON the same targets link against
// libFuzzer instead for open-ended, coverage-guided fuzzing.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::vector<std::string> corpus;
  long iterations = 20000;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "-runs=", 6) == 0) {
      iterations = std::atol(argv[i] + 6);
      continue;
    }
    std::ifstream in(argv[i], std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    corpus.push_back(ss.str());
  }
  const double specials[] = {0.0,
                             -0.0,
                             1.0,
                             -1.0,
                             1e308,
                             -1e308,
                             1e-308,
                             5e-324,
                             2.0,
                             100.0,
                             __builtin_nan(""),
                             __builtin_inf(),
                             -__builtin_inf(),
                             1e5,
                             1.5707963267948966};
  if (corpus.empty()) corpus.push_back("wavelength_nm,r,g,b\n400,0.1,0.2,0.3\n700,0.3,0.2,0.1\n");
  std::mt19937_64 rng(12345);
  for (const auto& c : corpus)
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(c.data()), c.size());
  for (long it = 0; it < iterations; ++it) {
    std::string s = corpus[rng() % corpus.size()];
    const int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = s.empty() ? 0 : rng() % s.size();
      switch (rng() % 6) {
        case 0:
          if (!s.empty()) s[pos] = static_cast<char>(rng());
          break;
        case 1:
          s.insert(pos, 1, "0123456789.,-+eE\n#naif"[rng() % 22]);
          break;
        case 2:
          if (!s.empty()) s.erase(pos, 1 + rng() % 8);
          break;
        case 3:
          s += corpus[rng() % corpus.size()].substr(0, rng() % 64);
          break;
        case 4: {
          const double v = specials[rng() % (sizeof specials / sizeof specials[0])];
          s.insert(pos, reinterpret_cast<const char*>(&v), sizeof v);
          break;
        }
        case 5:
          if (!s.empty()) s.resize(rng() % (s.size() + 1));
          break;
      }
    }
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  std::printf("%ld mutated inputs + %zu seeds: no crash\n", iterations, corpus.size());
  return 0;
}
