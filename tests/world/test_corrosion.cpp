#include <gtest/gtest.h>

#include "ara/world/builders.hpp"
#include "ara/world/corrosion.hpp"
#include "corrosion_definition.hpp"

using namespace ara;

namespace {
core::Region plate_with_holes() {
  core::Region r;
  r.outline = world::rectangle({0, 0}, {0.6, 0.4});
  r.holes = world::bolt_pattern({0.1, 0}, 2, 3, 0.08, 0.03);
  return r;
}

int count_on_face(const core::RegionRaster& raster) {
  int n = 0;
  for (int r = 0; r < raster.rows(); ++r)
    for (int c = 0; c < raster.cols(); ++c) n += raster.centre_inside(c, r) ? 1 : 0;
  return n;
}
}  // namespace

TEST(Corrosion, CoverageIsExactToOneCell) {
  const core::Region face = plate_with_holes();
  const core::RegionRaster raster(face, 0.002);
  const int cells = count_on_face(raster);
  for (const double coverage : {0.0, 0.05, 0.2, 0.5, 1.0}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " coverage " << coverage);
      const world::FaceTexture tex(raster, world::Corrosion{seed, coverage, 0.04}, 99);
      EXPECT_NEAR(tex.corroded_fraction(), coverage, 1.5 / cells);
      // Count it independently: corroded cells are only where the face is.
      int corroded = 0, off_face = 0;
      for (int r = 0; r < raster.rows(); ++r)
        for (int c = 0; c < raster.cols(); ++c) {
          const bool d = tex.defect_at(raster.cell_centre(c, r));
          corroded += d ? 1 : 0;
          off_face += (d && !raster.centre_inside(c, r)) ? 1 : 0;
        }
      EXPECT_EQ(off_face, 0);
      EXPECT_NEAR(static_cast<double>(corroded) / cells, coverage, 1.5 / cells);
    }
  }
}

// FaceTexture (the renderer's and the defect map's truth) is the model's definition, computed in
// corrosion_definition.hpp without it, cell for cell: a face with holes, several seeds, coverages
// and patch scales.
TEST(Corrosion, FaceTextureIsTheDefinition) {
  const core::Region face = plate_with_holes();
  const core::RegionRaster raster(face, world::kFaceTexel);
  for (const double coverage : {0.05, 0.25, 0.6}) {
    for (const double scale : {0.04, 0.015}) {
      for (std::uint64_t seed : {1u, 12u}) {
        SCOPED_TRACE(testing::Message() << "seed " << seed << " coverage " << coverage << " scale " << scale);
        const world::Corrosion c{seed, coverage, scale};
        const world::FaceTexture tex(raster, c, 99);
        const world::testing::DefinedCorrosion truth(face, c);
        ASSERT_EQ(static_cast<int>(truth.cells_on_face()), count_on_face(raster));
        int mismatch = 0, corroded = 0;
        for (int r = 0; r < truth.rows(); ++r)
          for (int k = 0; k < truth.cols(); ++k) {
            const Eigen::Vector2d p = truth.cell_centre(k, r);
            mismatch += tex.defect_at(p) != truth.defect_at(p);
            corroded += truth.defect_at(p);
          }
        EXPECT_NEAR(corroded, coverage * truth.cells_on_face(), 1.0);
        EXPECT_EQ(mismatch, 0);
      }
    }
  }
}

TEST(Corrosion, HolesAndOutsideAreNeverCorroded) {
  const core::Region face = plate_with_holes();
  const core::RegionRaster raster(face, 0.002);
  const world::FaceTexture tex(raster, world::Corrosion{5, 1.0, 0.04}, 1);
  EXPECT_FALSE(tex.defect_at({0.02, 0.04}));  // centre of a bolt hole
  EXPECT_FALSE(tex.defect_at({0.5, 0.0}));    // outside the plate
  EXPECT_TRUE(tex.defect_at({-0.2, 0.1}));    // full coverage: everything on steel
}

TEST(Corrosion, DeterministicInTheSeedAndDifferentAcrossSeeds) {
  const core::RegionRaster raster(plate_with_holes(), 0.002);
  const world::FaceTexture a(raster, world::Corrosion{7, 0.3, 0.04}, 1);
  const world::FaceTexture b(raster, world::Corrosion{7, 0.3, 0.04}, 1);
  const world::FaceTexture c(raster, world::Corrosion{8, 0.3, 0.04}, 1);
  int same_ab = 0, same_ac = 0, total = 0;
  for (int r = 0; r < raster.rows(); ++r)
    for (int k = 0; k < raster.cols(); ++k) {
      if (!raster.centre_inside(k, r)) continue;
      const Eigen::Vector2d p = raster.cell_centre(k, r);
      same_ab += a.defect_at(p) == b.defect_at(p);
      same_ac += a.defect_at(p) == c.defect_at(p);
      ++total;
    }
  EXPECT_EQ(same_ab, total);
  EXPECT_LT(same_ac, 0.8 * total);  // independent patterns at 30 % agree on ~58 % of cells
}

TEST(Corrosion, PatchesAreBlobsNotSaltAndPepper) {
  // A rust patch of scale s: most corroded cells have corroded neighbours.
  const core::RegionRaster raster(plate_with_holes(), 0.002);
  const world::FaceTexture tex(raster, world::Corrosion{3, 0.25, 0.04}, 1);
  int corroded = 0, with_neighbour = 0;
  for (int r = 1; r + 1 < raster.rows(); ++r)
    for (int c = 1; c + 1 < raster.cols(); ++c) {
      if (!tex.defect_at(raster.cell_centre(c, r))) continue;
      ++corroded;
      with_neighbour += tex.defect_at(raster.cell_centre(c + 1, r)) && tex.defect_at(raster.cell_centre(c, r + 1));
    }
  ASSERT_GT(corroded, 0);
  EXPECT_GT(static_cast<double>(with_neighbour) / corroded, 0.8);
}
