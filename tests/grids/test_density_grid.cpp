// DensityGrid (host/grids/density_grid.h): OpenVDB and NanoVDB files written here with known values, read back
// and sampled; every bad input gives a SceneError that names the file (and the grid) at the caller's location.
#include <gtest/gtest.h>
#include <nanovdb/util/IO.h>
#include <nanovdb/util/OpenToNanoVDB.h>
#include <openvdb/openvdb.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "host/grids/density_grid.h"

using namespace lc;

namespace {

const FileLoc kLoc{"scene.pbrt", 12, 3};

std::string tempPath(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / "lc_density_grid_test";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

// A 4x3x2 block of voxels, value 1 + x + 10 y + 100 z at index (x, y, z), voxel size 0.5, offset (1, 2, 3).
openvdb::FloatGrid::Ptr rampGrid(const std::string& name) {
    openvdb::initialize();
    openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(0.f);
    g->setName(name);
    openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(0.5);
    xf->postTranslate(openvdb::Vec3d(1, 2, 3));
    g->setTransform(xf);
    auto acc = g->getAccessor();
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) acc.setValue(openvdb::Coord(x, y, z), 1.f + x + 10.f * y + 100.f * z);
    return g;
}

void writeVdb(const std::string& path, openvdb::GridPtrVec grids) {
    openvdb::io::File f(path);
    f.write(grids);
    f.close();
}

// World position of index (x, y, z) of rampGrid.
Point3 world(float x, float y, float z) { return Point3(1 + 0.5f * x, 2 + 0.5f * y, 3 + 0.5f * z); }

std::string errorOf(const std::string& file, const std::string& grid) {
    try {
        DensityGrid::load(file, grid, kLoc);
    } catch (const SceneError& e) {
        EXPECT_EQ(e.location().file, kLoc.file);
        EXPECT_EQ(e.location().line, kLoc.line);
        return e.message();
    }
    return "";
}

void expectRampValues(const DensityGrid& g) {
    // Voxel centres give the stored values exactly; midpoints interpolate linearly.
    EXPECT_FLOAT_EQ(g.density(world(0, 0, 0)), 1.f);
    EXPECT_FLOAT_EQ(g.density(world(3, 2, 1)), 1.f + 3 + 20 + 100);
    EXPECT_NEAR(g.density(world(1.5f, 1, 0)), 1.f + 1.5f + 10, 1e-4f);
    EXPECT_NEAR(g.density(world(2, 0.5f, 0.5f)), 1.f + 2 + 5 + 50, 1e-4f);
    // Half a voxel beyond the last one: halfway toward the background 0.
    EXPECT_NEAR(g.density(world(4, 0, 0) - Vec3(0.25f, 0, 0)), 0.5f * (1.f + 3), 1e-4f);
    // Outside the bounds: the background.
    EXPECT_EQ(g.density(world(-5, 0, 0)), 0.f);
    EXPECT_EQ(g.density(world(0, 0, 50)), 0.f);
    EXPECT_FLOAT_EQ(g.maxDensity(), 124.f);
    EXPECT_EQ(g.activeVoxels(), 24u);
    // The bounds hold every point where the interpolation is nonzero: one voxel around the active ones.
    Bounds3 b = g.worldBounds();
    EXPECT_TRUE(b.inside(world(-0.99f, -0.99f, -0.99f)));
    EXPECT_TRUE(b.inside(world(3.99f, 2.99f, 1.99f)));
    EXPECT_FALSE(b.inside(world(5.1f, 0, 0)));
    EXPECT_FALSE(b.inside(world(0, -2.1f, 0)));
}

}  // namespace

TEST(DensityGrid, ReadsAnOpenVDBFloatGridAndInterpolates) {
    std::string path = tempPath("ramp.vdb");
    writeVdb(path, {rampGrid("density")});
    DensityGrid g = DensityGrid::load(path, "density", kLoc);
    EXPECT_EQ(g.name(), "density");
    expectRampValues(g);
}

TEST(DensityGrid, PicksTheNamedGridTheOnlyOneOrDensity) {
    std::string path = tempPath("two.vdb");
    openvdb::FloatGrid::Ptr other = openvdb::FloatGrid::create(0.f);
    other->setName("temperature");
    other->getAccessor().setValue(openvdb::Coord(0, 0, 0), 7.f);
    writeVdb(path, {other, rampGrid("density")});
    EXPECT_EQ(DensityGrid::load(path, "temperature", kLoc).maxDensity(), 7.f);
    DensityGrid unnamed = DensityGrid::load(path, "", kLoc);  // two grids: "density"
    EXPECT_EQ(unnamed.name(), "density");
    EXPECT_EQ(unnamed.maxDensity(), 124.f);
    std::string e = errorOf(path, "smoke");
    EXPECT_NE(e.find("no grid \"smoke\""), std::string::npos) << e;
    EXPECT_NE(e.find("\"density\""), std::string::npos) << e;  // lists what the file has
    EXPECT_NE(e.find("\"temperature\""), std::string::npos) << e;

    std::string single = tempPath("single.vdb");
    writeVdb(single, {other});
    EXPECT_EQ(DensityGrid::load(single, "", kLoc).name(), "temperature");  // the only grid
    std::string ambiguous = tempPath("ambiguous.vdb");
    openvdb::FloatGrid::Ptr third = rampGrid("smoke");
    writeVdb(ambiguous, {other, third});
    e = errorOf(ambiguous, "");
    EXPECT_NE(e.find("several grids"), std::string::npos) << e;
}

TEST(DensityGrid, ReadsANanoVDBFile) {
    std::string path = tempPath("ramp.nvdb");
    nanovdb::io::writeGrid(path, nanovdb::openToNanoVDB(*rampGrid("density")));
    DensityGrid g = DensityGrid::load(path, "density", kLoc);
    expectRampValues(g);
    EXPECT_NE(errorOf(path, "smoke").find("smoke"), std::string::npos);
}

TEST(DensityGrid, EmptyGridHasNoBoundsAndZeroDensity) {
    std::string path = tempPath("empty.vdb");
    openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(0.f);
    g->setName("density");
    writeVdb(path, {g});
    DensityGrid d = DensityGrid::load(path, "density", kLoc);
    EXPECT_TRUE(d.worldBounds().empty());
    EXPECT_EQ(d.maxDensity(), 0.f);
    EXPECT_EQ(d.density(Point3(0, 0, 0)), 0.f);
}

TEST(DensityGrid, BadInputsAreSceneErrorsNamingTheFile) {
    std::string missing = tempPath("does-not-exist.vdb");
    std::filesystem::remove(missing);
    EXPECT_NE(errorOf(missing, "density").find("cannot open density grid file \"" + missing + "\""),
              std::string::npos);

    std::string wrongExt = tempPath("grid.txt");
    std::ofstream(wrongExt) << "not a grid";
    EXPECT_NE(errorOf(wrongExt, "").find(".vdb (OpenVDB) or .nvdb (NanoVDB)"), std::string::npos);

    std::string garbage = tempPath("garbage.vdb");
    std::ofstream(garbage) << "this is not an OpenVDB file";
    std::string e = errorOf(garbage, "density");
    EXPECT_NE(e.find("cannot read density grid \"" + garbage + "\""), std::string::npos) << e;

    std::string garbageNano = tempPath("garbage.nvdb");
    std::ofstream(garbageNano) << "this is not a NanoVDB file";
    e = errorOf(garbageNano, "density");
    EXPECT_NE(e.find(garbageNano), std::string::npos) << e;

    std::string vec = tempPath("vector.vdb");
    openvdb::Vec3SGrid::Ptr v = openvdb::Vec3SGrid::create();
    v->setName("velocity");
    v->getAccessor().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 2, 3));
    writeVdb(vec, {v});
    e = errorOf(vec, "velocity");
    EXPECT_NE(e.find("must hold floats"), std::string::npos) << e;

    std::string negative = tempPath("negative.vdb");
    openvdb::FloatGrid::Ptr n = rampGrid("density");
    n->getAccessor().setValue(openvdb::Coord(1, 1, 1), -2.f);
    writeVdb(negative, {n});
    e = errorOf(negative, "density");
    EXPECT_NE(e.find("negative densities"), std::string::npos) << e;
    EXPECT_NE(e.find(negative), std::string::npos) << e;

    std::string nan = tempPath("nan.vdb");
    openvdb::FloatGrid::Ptr q = rampGrid("density");
    q->getAccessor().setValue(openvdb::Coord(2, 0, 0), std::numeric_limits<float>::quiet_NaN());
    writeVdb(nan, {q});
    e = errorOf(nan, "density");
    EXPECT_NE(e.find("NaN or infinite"), std::string::npos) << e;
}

// NanoVDB trusts the offsets and sizes in its files: DensityGrid::load checks them (the sizes against the
// file, the node pointers and checksum with NanoVDB's validator) so that a corrupt file is a SceneError.
TEST(DensityGrid, CorruptNanoVDBFilesAreSceneErrorsNotCrashes) {
    std::string path = tempPath("good.nvdb");
    nanovdb::io::writeGrid(path, nanovdb::openToNanoVDB(*rampGrid("density")));
    std::ifstream in(path, std::ios::binary);
    const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(good.size(), 16u + 176u);
    auto withBytes = [&](const std::string& bytes) {
        std::string p = tempPath("corrupt.nvdb");
        std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
        return p;
    };
    // The first grid's MetaData follows the 16-byte header and starts with its uint64 gridSize.
    std::string huge = good;
    const uint64_t big = uint64_t(1) << 40;
    std::memcpy(&huge[16], &big, sizeof(big));
    std::string p = withBytes(huge);
    std::string e = errorOf(p, "density");
    EXPECT_NE(e.find("grid \"density\" claims 1099511627776 bytes in memory and"), std::string::npos) << e;
    EXPECT_NE(e.find(p), std::string::npos) << e;
    // Cut in the header, the metadata, the name (NanoVDB's reader ran past an unterminated name) and the grid.
    for (size_t n = 0; n < good.size(); n += n < 1400 ? 1 : 9973) {
        e = errorOf(withBytes(good.substr(0, n)), "density");
        EXPECT_FALSE(e.empty()) << "truncated at " << n << " loaded";
    }
    // A flipped byte in the header, the metadata, the grid, tree and root data and the start of the upper node
    // (every byte of the first 4096), and every 61st byte after: a SceneError, or (a voxel value, statistics)
    // a grid that loads and samples. The byte is flipped in place, and back. (Before nodesInside, a flip in
    // the tree's root offset, byte 898, crashed NanoVDB's own validator.)
    const std::string file = withBytes(good);
    std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
    auto put = [&](size_t at, char c) {
        io.seekp(std::streamoff(at));
        io.put(c);
        io.flush();
    };
    int errors = 0;
    for (size_t i = 0; i < good.size(); i += i < 4096 ? 1 : 61) {
        put(i, char(good[i] ^ 0x5a));
        try {
            DensityGrid g = DensityGrid::load(file, "density", kLoc);
            (void)g.density(world(1, 1, 1));
            (void)g.density(world(-0.5f, 2.5f, 1.5f));
        } catch (const SceneError&) {
            ++errors;
        }
        put(i, good[i]);
    }
    EXPECT_GT(errors, 0);
}

// A real file (scenes/volumes/smoke.vdb, from the Cortex project: see scenes/SOURCES.md), read both through
// DensityGrid (converted to NanoVDB) and directly with OpenVDB: the same voxels and values.
TEST(DensityGrid, ReadsARealSmokeVolumeAsOpenVDBDoes) {
    const std::string path = "scenes/volumes/smoke.vdb";
    DensityGrid g = DensityGrid::load(path, "", kLoc);
    EXPECT_EQ(g.name(), "density");
    EXPECT_EQ(g.activeVoxels(), 1049275u);  // as SOURCES.md records

    openvdb::initialize();
    openvdb::io::File file(path);
    file.open();
    openvdb::FloatGrid::Ptr ref = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
    file.close();
    ASSERT_TRUE(ref);
    float lo = 0, hi = 0;
    bool first = true;
    size_t checked = 0, mismatches = 0;
    const openvdb::math::Transform& xf = ref->transform();
    Bounds3 b = g.worldBounds();
    for (auto it = ref->cbeginValueOn(); it; ++it) {
        float v = *it;
        lo = first ? v : std::min(lo, v);
        hi = first ? v : std::max(hi, v);
        first = false;
        if (!it.isVoxelValue() || (checked++ % 97) != 0) continue;
        openvdb::Vec3d w = xf.indexToWorld(it.getCoord());
        Point3 p(float(w.x()), float(w.y()), float(w.z()));
        EXPECT_TRUE(b.inside(p));
        // At a voxel centre the trilinear lookup is the voxel's value (up to the float index transform).
        if (std::abs(g.density(p) - v) > 1e-4f * std::max(1.f, v)) ++mismatches;
    }
    EXPECT_GT(checked, 1000000u);
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(lo, 0.f);
    EXPECT_FLOAT_EQ(g.maxDensity(), hi);
    EXPECT_NEAR(hi, 5.7f, 0.05f);  // SOURCES.md: density 1e-5..5.7
}
