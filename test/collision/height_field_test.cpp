// The surface raster's dilation (src/collision/height_field.hpp, prepareSurelyWithin) against its
// definition, cell by cell: the height below which a point of cell n is surely closer than s to
// a column is the largest top_c + sqrt(s^2 - dmax(n, c)^2) - 1 cm over the cells c whose farthest
// point lies within s of n's (dmax < s), in the same float arithmetic. surelyWithin() is asked
// just below and at that height, so the test pins each cell's value exactly.
#include "collision/height_field.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace torrt;

TEST(HeightField, DilationEqualsItsDefinitionInEveryCell) {
  Rng rng(21);
  for (const double s : {0.45, 1.3, 2.0}) {
    const double cell = 0.2;
    const int nx = 37, ny = 23;  // cells of the raster (points at their centres, some cells empty)
    std::vector<Vec3f> pts;
    std::vector<float> top(static_cast<std::size_t>(nx * ny), -std::numeric_limits<float>::infinity());
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (rng.uniform() < 0.3) continue;
        const float z = static_cast<float>(rng.uniform(-2.0, 15.0));
        pts.emplace_back(static_cast<float>((i + 0.5) * cell), static_cast<float>((j + 0.5) * cell), z);
        top[static_cast<std::size_t>(j * nx + i)] = z;
      }
    // The corners pin the bounds to the raster's: cells [0, nx) x [0, ny) of `cell`.
    pts.emplace_back(0.0f, 0.0f, -3.0f);
    pts.emplace_back(static_cast<float>(nx * cell - 1e-3), static_cast<float>(ny * cell - 1e-3), -3.0f);
    top[0] = std::max(top[0], -3.0f);
    float& last = top[static_cast<std::size_t>(nx * ny - 1)];
    last = std::max(last, -3.0f);
    Aabb bounds;
    for (const Vec3f& p : pts) bounds.extend(p.cast<double>());
    HeightField field(pts, bounds, cell);
    ASSERT_EQ(field.cells(), static_cast<std::size_t>(nx * ny));
    field.prepareSurelyWithin(s);
    const int r = static_cast<int>(std::ceil(s / cell));
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        float want = -std::numeric_limits<float>::infinity();
        for (int dj = -r; dj <= r; ++dj)
          for (int di = -r; di <= r; ++di) {
            const int ci = i + di, cj = j + dj;
            if (ci < 0 || cj < 0 || ci >= nx || cj >= ny) continue;
            const double dmax = cell * std::hypot(std::abs(di) + 1.0, std::abs(dj) + 1.0);
            if (!(dmax < s)) continue;
            const float lift = static_cast<float>(std::sqrt(s * s - dmax * dmax) - 0.01);
            want = std::max(want, top[static_cast<std::size_t>(cj * nx + ci)] + lift);
          }
        const Vec3 centre((i + 0.5) * cell, (j + 0.5) * cell, 0.0);
        if (std::isinf(want)) {
          EXPECT_FALSE(field.surelyWithin(Vec3(centre.x(), centre.y(), -1e30))) << "cell " << i << ", " << j;
          continue;
        }
        const double below = std::nextafter(want, -std::numeric_limits<float>::infinity());
        EXPECT_TRUE(field.surelyWithin(Vec3(centre.x(), centre.y(), below)))
            << "cell " << i << ", " << j << ", s " << s;
        EXPECT_FALSE(field.surelyWithin(Vec3(centre.x(), centre.y(), want)))
            << "cell " << i << ", " << j << ", s " << s;
      }
  }
}
