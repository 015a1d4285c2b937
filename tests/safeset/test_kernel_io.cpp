// Kernel files, sidecars, the loader's checks, membership queries and the cache.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model/error.hpp"
#include "safeset/kernel_cache.hpp"
#include "safeset/kernel_io.hpp"

using namespace advroad;
namespace fs = std::filesystem;

namespace {

class KernelFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("advroad-kernel-io-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    spec_ = paper_spec(VehicleParams{}, LaneWidths{}, 0.05, 21, 17, 27);
    kernel_ = compute_kernel(spec_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  KernelSpec spec_;
  Kernel kernel_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST_F(KernelFiles, BinIsTheReferenceLayoutAndRoundTrips) {
  write_kernel(kernel_, path("k.bin"));
  const std::string bytes = slurp(path("k.bin"));
  ASSERT_EQ(bytes.size(), static_cast<std::size_t>(spec_.cell_count()));
  // d fastest, then mu, then v.
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[spec_.index(10, 8, 3)]), kernel_.safe[spec_.index(10, 8, 3)]);
  EXPECT_TRUE(fs::exists(path("k.json")));
  const Kernel back = read_kernel(path("k.bin"), spec_);
  EXPECT_EQ(back.safe, kernel_.safe);
  EXPECT_EQ(back.stats.safe_cells, kernel_.stats.safe_cells);
  EXPECT_EQ(back.spec.d.n, 21);
  EXPECT_DOUBLE_EQ(back.spec.kappa_max, 0.05);
}

TEST_F(KernelFiles, NpyHasNumpyHeaderAndShape) {
  write_kernel(kernel_, path("k.npy"));
  const std::string bytes = slurp(path("k.npy"));
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(1, 5), "NUMPY");
  const std::size_t header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  EXPECT_NE(bytes.find("'shape': (27, 17, 21)"), std::string::npos);
  EXPECT_NE(bytes.find("'descr': '|b1'"), std::string::npos);
  EXPECT_EQ(bytes.size(), 10 + header_len + spec_.cell_count());
  EXPECT_EQ(read_kernel(path("k.npy")).safe, kernel_.safe);
}

TEST_F(KernelFiles, MembershipUsesNearestCell) {
  const ReducedState<double> inside = spec_.cell_state(spec_.index(10, 8, 3));
  EXPECT_EQ(kernel_contains(kernel_, inside), kernel_.safe[spec_.index(10, 8, 3)] != 0);
  const ReducedState<double> nudged{inside.d + spec_.d.step() * 0.4, inside.mu - spec_.mu.step() * 0.4, inside.v};
  EXPECT_EQ(kernel_contains(kernel_, nudged), kernel_contains(kernel_, inside));
  EXPECT_FALSE(kernel_contains(kernel_, {5.0, 0.0, 1.0}));
  EXPECT_FALSE(kernel_contains(kernel_, {0.0, 0.0, -3.0}));
  EXPECT_TRUE(kernel_contains(kernel_, {0.0, 0.0, 0.0}));  // standing still on the centre line is safe
}

TEST_F(KernelFiles, TruncatedFileIsRejectedWithItsName) {
  write_kernel(kernel_, path("k.bin"));
  fs::resize_file(path("k.bin"), 100);
  try {
    read_kernel(path("k.bin"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k.bin"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST_F(KernelFiles, SidecarMismatchNamesTheParameter) {
  write_kernel(kernel_, path("k.bin"));
  KernelSpec other = spec_;
  other.kappa_max = 0.04;
  try {
    read_kernel(path("k.bin"), other);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kappa_max"), std::string::npos) << e.what();
  }
  other = spec_;
  other.lane.left = 1.5;
  EXPECT_THROW(read_kernel(path("k.bin"), other), InputError);
}

TEST_F(KernelFiles, MissingOrMalformedFilesAreInputErrors) {
  EXPECT_THROW(read_kernel(path("none.bin")), InputError);
  write_kernel(kernel_, path("k.bin"));
  fs::remove(path("k.json"));
  EXPECT_THROW(read_kernel(path("k.bin")), InputError);
  write_kernel(kernel_, path("k.bin"));
  std::ofstream(path("k.json")) << "{ not json";
  EXPECT_THROW(read_kernel(path("k.bin")), InputError);
  EXPECT_THROW(write_kernel(kernel_, path("k.txt")), InputError);
  EXPECT_THROW(write_kernel(kernel_, path("no/such/folder/k.bin")), InputError);
}

TEST_F(KernelFiles, CacheComputesOnceAndKeysOnEveryParameter) {
  KernelCache cache(path("cache"));
  EXPECT_FALSE(cache.contains(spec_));
  const Kernel first = cache.get(spec_);
  EXPECT_TRUE(cache.contains(spec_));
  EXPECT_GT(first.stats.passes, 0);
  const Kernel again = cache.get(spec_);
  EXPECT_EQ(again.safe, first.safe);
  KernelSpec wider = spec_;
  wider.lane = {1.3, 1.3};
  EXPECT_NE(cache.path_for(wider), cache.path_for(spec_));
  KernelSpec heavier = spec_;
  heavier.car.a_comb_max = 1.7;
  EXPECT_NE(cache.path_for(heavier), cache.path_for(spec_));
  // A damaged entry is recomputed, not trusted.
  fs::resize_file(cache.path_for(spec_), 10);
  EXPECT_EQ(cache.get(spec_).safe, first.safe);
}
