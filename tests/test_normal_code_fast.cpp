// encode_normal (the neighbourhood search) against encode_normal_reference
// (the brute force over all 2048 codes): identical codes on random vectors of
// every scale, on the table's own entries and the midpoints between them (the
// near ties), on poles, equator, axes, signed zeros, tiny, huge and
// non-finite vectors, and on every normal the importer computes for the real
// .vox models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <set>

#include "core/cvr_read.h"
#include "import/normal_code.h"
#include "import/vox_import.h"
#include "import/voxel_normals.h"
#include "tests/testutil.h"

namespace fs = std::filesystem;
using namespace cvrsplat;
using core::Vec3f;

namespace {

// Compares both encoders on V and its negation (or its 2^k scalings); counts the vectors checked.
class Checker {
 public:
  void operator()(const Vec3f& v) {
    one(v);
    one({-v[0], -v[1], -v[2]});
  }
  void scaled(const Vec3f& v) {
    for (int e : {-75, -70, -64, -40, -1, 0, 1, 20, 60, 63, 64, 100}) {
      (*this)({std::ldexp(v[0], e), std::ldexp(v[1], e), std::ldexp(v[2], e)});
    }
  }
  size_t checked() const { return checked_; }
  void one(const Vec3f& v) {
    ++checked_;
    const uint16_t fast = import::encode_normal(v), ref = import::encode_normal_reference(v);
    if (fast != ref && failures_++ < 20)
      ADD_FAILURE() << "(" << v[0] << ", " << v[1] << ", " << v[2] << ") [bits " << bits(v[0]) << " "
                    << bits(v[1]) << " " << bits(v[2]) << "]: fast " << fast << ", reference " << ref;
  }
  static uint32_t bits(float f) {
    uint32_t b;
    std::memcpy(&b, &f, 4);
    return b;
  }

 private:
  size_t checked_ = 0;
  int failures_ = 0;
};

Vec3f spherical(double theta, double phi) {  // the table's convention (cvr-format §3.1)
  return {float(std::cos(phi) * std::sin(theta)), float(-std::sin(phi) * std::sin(theta)), float(std::cos(theta))};
}

}  // namespace

TEST(NormalCodeFast, RandomVectorsOfEveryScale) {
  Checker check;
  std::mt19937 rng(20261213);
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_int_distribution<int> scale(-70, 62), small(-7, 7), kind(0, 3);
  std::uniform_int_distribution<uint32_t> any;
  while (check.checked() < 1'000'000) {
    Vec3f v;
    switch (kind(rng)) {
      case 0:  // directions, unit length
      case 1: {  // directions, any magnitude
        v = {g(rng), g(rng), g(rng)};
        const float k = std::ldexp(1.f, kind(rng) == 0 ? 0 : scale(rng));
        for (float& c : v) c *= k;
        break;
      }
      case 2:  // small integer sums, as a voxel neighbourhood gives
        v = {float(small(rng)), float(small(rng)), float(small(rng))};
        break;
      default:  // any bit pattern (non-finite, subnormal, huge)
        for (float& c : v) {
          const uint32_t b = any(rng);
          std::memcpy(&c, &b, 4);
        }
    }
    check(v);
  }
  std::printf("%zu random vectors compared\n", check.checked());
}

TEST(NormalCodeFast, TableEntriesAndTheMidpointsBetweenThem) {
  Checker check;
  const auto& table = core::normal_table();
  const double polar = (M_PI / 2) / 23, azim = 2 * M_PI / 88;
  auto near = [&](const Vec3f& v) {  // the vector and its one-ulp neighbours per component
    check.scaled(v);
    for (int a = 0; a < 3; ++a)
      for (float to : {-2.f, 2.f}) {
        Vec3f w = v;
        w[a] = std::nextafter(w[a], to);
        check(w);
      }
  };
  for (const Vec3f& t : table) near(t);
  for (int r = 0; r <= 23; ++r)
    for (int a = 0; a < 88; ++a) {
      const double half[4][2] = {{0.5, 0.5}, {0.5, 0.0}, {0.0, 0.5}, {0.5, -0.5}};
      for (const auto& h : half)  // exact midpoints (row 23 + 0.5: beyond the equator)
        near(spherical((r + h[0]) * polar, (a + h[1]) * azim));
      // Midpoints as float sums of neighbouring entries: within a row, across rows, diagonally.
      const int code = r == 0 ? 0 : 89 * r - a;
      const int right = r == 0 ? 0 : 89 * r - (a + 1);
      const int below = std::min(2047, 89 * (r + 1) - a), diag = std::min(2047, 89 * (r + 1) - (a + 1));
      for (int other : {right, below, diag}) {
        const Vec3f& p = table[code];
        const Vec3f& q = table[other];
        near({p[0] + q[0], p[1] + q[1], p[2] + q[2]});
        near({p[0] - q[0], p[1] - q[1], p[2] - q[2]});  // the midpoint of p and −q
      }
    }
  std::printf("%zu vectors at and between table entries compared\n", check.checked());
}

TEST(NormalCodeFast, PolesEquatorAxesZerosAndNonFinite) {
  Checker check;
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const float tiny = std::numeric_limits<float>::denorm_min(), fmin = std::numeric_limits<float>::min();
  const float fmax = std::numeric_limits<float>::max();
  const float values[] = {0.f, -0.f, 1.f, -1.f, tiny, -tiny, fmin, 1e-20f, 1e-23f, 1e-7f, 0.5f,
                          1e19f, 2e19f, fmax, inf, -inf, nan};
  for (float x : values)
    for (float y : values)
      for (float z : values) check({x, y, z});
  // Near the pole every azimuth nearly ties; on the equator +n and −n do.
  for (int i = 0; i < 880; ++i) {  // ten per azimuth step
    const double phi = i * (2 * M_PI / 880);
    for (double theta : {0.0, 1e-6, 1e-3, 0.01, 0.05, 0.068, 0.0683, 0.1, M_PI / 2 - 0.01, M_PI / 2 - 1e-6,
                         M_PI / 2, M_PI / 2 + 1e-6, M_PI / 2 + 0.01})
      check.scaled(spherical(theta, phi));
  }
  std::printf("%zu pole, equator, axis and special vectors compared\n", check.checked());
}

TEST(NormalCodeFast, EveryNormalTheImporterComputesForTheRealModels) {
  const std::string dir = test::voxels_dir();
  if (dir.empty()) GTEST_SKIP() << "no .vox models (set CVRSPLAT_VOXELS)";
  // The importer encodes R·n with R a signed axis permutation (the scene's
  // rotation, the y flip and the quarter turns: vox_import.h), so every
  // surface normal is checked under all 48 of them (24 up to the sign,
  // which both encoders fold exactly: negating n negates every product).
  std::set<std::array<uint32_t, 3>> seen;
  Checker check;
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".vox") continue;
    auto bytes = core::read_file_bytes(e.path().string());
    ASSERT_TRUE(bytes) << bytes.error().to_string();
    auto scene = import::parse_vox(*bytes, e.path().string());
    ASSERT_TRUE(scene) << scene.error().to_string();
    ++files;
    for (const import::VoxModel& vm : scene->models) {
      import::VoxelGrid grid{std::min(vm.sx, 256), std::min(vm.sy, 256), std::min(vm.sz, 256), {}};
      grid.filled.assign(size_t(grid.sx) * grid.sy * grid.sz, 0);
      for (const auto& v : vm.voxels)
        if (v[0] < grid.sx && v[1] < grid.sy && v[2] < grid.sz)
          grid.filled[(size_t(v[2]) * grid.sy + v[1]) * grid.sx + v[0]] = 1;
      for (int radius : {2, 3})  // the fuzz target's and the default radius
        for (const import::SurfaceVoxel& s : import::surface_voxels(grid, radius)) {
          std::array<uint32_t, 3> key;
          std::memcpy(key.data(), s.normal.data(), sizeof key);
          if (!seen.insert(key).second) continue;
          int perm[3] = {0, 1, 2};
          do {
            for (int signs = 0; signs < 4; ++signs) {
              Vec3f v;
              // The signs also give zero components both signs, as the products in R·n can.
              for (int a = 0; a < 3; ++a) v[a] = (signs >> a & 1 ? -1.f : 1.f) * s.normal[perm[a]];
              check.one(v);
            }
          } while (std::next_permutation(perm, perm + 3));
        }
    }
  }
  EXPECT_EQ(files, 28u);
  std::printf("%zu distinct surface normals of %zu models, %zu vectors compared\n", seen.size(), files,
              check.checked());
}
