#include "host/grids/density_grid.h"

// OpenVDB first: NanoVDB's GridValidator.h uses std::cerr without including <iostream>.
#include <openvdb/openvdb.h>
// NanoVDB is header-only.
#include <nanovdb/util/GridValidator.h>
#include <nanovdb/util/IO.h>
#include <nanovdb/util/OpenToNanoVDB.h>
#include <nanovdb/util/SampleFromVoxels.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <vector>

namespace lc {

struct DensityGrid::Impl {
    nanovdb::GridHandle<nanovdb::HostBuffer> handle;
    const nanovdb::FloatGrid* grid = nullptr;
    std::string name;
    float maxValue = 0, background = 0;
    Bounds3 bounds;
};

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string describe(const std::string& filename, const std::string& gridName) {
    return "\"" + filename + "\"" + (gridName.empty() ? "" : " grid \"" + gridName + "\"");
}

// The grid to read among a file's grid names: gridName if given, else the only grid, else "density" (the name
// pbrt-v4's nanovdb medium reads by default).
std::string chooseGrid(const std::vector<std::string>& names, const std::string& filename,
                       const std::string& gridName, const FileLoc& loc) {
    auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
    if (names.empty()) errorAt(loc, describe(filename, "") + " holds no grid");
    if (!gridName.empty()) {
        if (!has(gridName))
            errorAt(loc, describe(filename, "") + " has no grid \"" + gridName + "\" (it has " + list + ")");
        return gridName;
    }
    if (names.size() == 1) return names[0];
    if (has("density")) return "density";
    errorAt(loc, describe(filename, "") + " holds several grids (" + list + ") and none is \"density\": name one");
}

// OpenVDB file: the chosen float grid, converted to NanoVDB with its min/max statistics.
nanovdb::GridHandle<nanovdb::HostBuffer> readOpenVDB(const std::string& filename, const std::string& gridName,
                                                      const FileLoc& loc) {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
    openvdb::io::File file(filename);
    file.open();  // throws openvdb::IoError on a missing or corrupt file
    std::vector<std::string> names;
    for (openvdb::io::File::NameIterator it = file.beginName(); it != file.endName(); ++it)
        names.push_back(it.gridName());
    openvdb::GridBase::Ptr base = file.readGrid(chooseGrid(names, filename, gridName, loc));
    file.close();
    openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid)
        errorAt(loc, describe(filename, base->getName()) + " is a " + base->valueType() +
                         " grid; a density grid must hold floats");
    return nanovdb::openToNanoVDB(*grid);
}

// Whether every node a float grid reaches lies inside its buffer of `size` bytes: NanoVDB follows the stored
// offsets (tree to its first nodes and root, root tiles and internal nodes to their children) without a check,
// and so does its own validator. Addresses are compared as integers.
bool nodesInside(const nanovdb::FloatGrid& grid, uint64_t size) {
    using Root = nanovdb::FloatTree::RootType;
    using Upper = Root::ChildNodeType;
    using Lower = Upper::ChildNodeType;
    using Leaf = Lower::ChildNodeType;
    const uintptr_t begin = reinterpret_cast<uintptr_t>(&grid), end = begin + size;
    auto inside = [&](uintptr_t at, uint64_t bytes) { return at >= begin && at <= end && end - at >= bytes; };
    auto offset = [](const void* from, int64_t by) { return reinterpret_cast<uintptr_t>(from) + uint64_t(by); };
    if (!inside(begin, sizeof(nanovdb::GridData) + sizeof(nanovdb::FloatTree))) return false;
    const auto* t = grid.tree().data();
    const uint64_t nodeSize[3] = {sizeof(Leaf), sizeof(Lower), sizeof(Upper)};
    for (int level = 0; level < 3; ++level)
        if (t->mNodeCount[level] > 0 &&
            !inside(offset(t, int64_t(t->mNodeOffset[level])), uint64_t(t->mNodeCount[level]) * nodeSize[level]))
            return false;
    const uintptr_t rootAt = offset(t, int64_t(t->mNodeOffset[3]));
    if (!inside(rootAt, sizeof(Root))) return false;
    const auto* root = reinterpret_cast<const Root*>(rootAt)->data();
    if (!inside(rootAt, Root::memUsage(root->mTableSize))) return false;
    for (uint32_t i = 0; i < root->mTableSize; ++i) {
        if (!root->tile(i)->isChild()) continue;
        const uintptr_t upperAt = offset(root, root->tile(i)->child);
        if (!inside(upperAt, sizeof(Upper))) return false;
        const auto* upper = reinterpret_cast<const Upper*>(upperAt)->data();
        for (uint32_t n = 0; n < Upper::SIZE; ++n) {
            if (!upper->mChildMask.isOn(n)) continue;
            const uintptr_t lowerAt = offset(upper, upper->mTable[n].child);
            if (!inside(lowerAt, sizeof(Lower))) return false;
            const auto* lower = reinterpret_cast<const Lower*>(lowerAt)->data();
            for (uint32_t m = 0; m < Lower::SIZE; ++m)
                if (lower->mChildMask.isOn(m) && !inside(offset(lower, lower->mTable[m].child), sizeof(Leaf)))
                    return false;
        }
    }
    return true;
}

// Whether the one grid in `handle` (as readGrid returns it) can be looked at: its header's magic, index, count
// and size agree with the buffer (GridHandle::grid() walks grids by their stored sizes until the index matches),
// its name ends inside its field, its blind metadata and a long name's blind data lie inside the buffer, and a
// float grid's nodes do (nodesInside).
bool gridInside(const nanovdb::GridHandle<nanovdb::HostBuffer>& handle) {
    const uint64_t size = handle.size();
    if (!handle.data() || size < sizeof(nanovdb::GridData)) return false;
    const auto* g = reinterpret_cast<const nanovdb::GridData*>(handle.data());
    if (g->mMagic != NANOVDB_MAGIC_NUMBER || g->mGridIndex != 0 || g->mGridCount == 0 || g->mGridSize > size ||
        !std::memchr(g->mGridName, 0, sizeof(g->mGridName)))
        return false;
    const uintptr_t begin = reinterpret_cast<uintptr_t>(g), end = begin + size;
    auto inside = [&](uintptr_t at, uint64_t bytes) { return at >= begin && at <= end && end - at >= bytes; };
    const uintptr_t metaAt = begin + uint64_t(g->mBlindMetadataOffset);
    if (g->mBlindMetadataCount > 0 &&
        !inside(metaAt, uint64_t(g->mBlindMetadataCount) * sizeof(nanovdb::GridBlindMetaData)))
        return false;
    for (uint32_t i = 0; i < g->mBlindMetadataCount; ++i) {
        const auto* m = reinterpret_cast<const nanovdb::GridBlindMetaData*>(metaAt) + i;
        if (m->mDataClass != nanovdb::GridBlindDataClass::GridName) continue;
        const uintptr_t nameAt = reinterpret_cast<uintptr_t>(m) + uint64_t(m->mByteOffset);
        if (m->mElementCount == 0 || !inside(nameAt, m->mElementCount) ||
            !std::memchr(reinterpret_cast<const void*>(nameAt), 0, size_t(m->mElementCount)))
            return false;
    }
    if (g->mGridType != nanovdb::GridType::Float) return true;  // load() refuses it without walking it
    return nodesInside(*reinterpret_cast<const nanovdb::FloatGrid*>(g), size);
}

// NanoVDB's reader trusts a file's segment headers and grid metadata: a grid name without its NUL is read past
// its buffer (strlen), and sizes are allocated as given. Walks them (seeking past the grids) before it does:
// each grid's metadata, name and data must lie inside the file, an uncompressed grid's size in memory must be its
// size on disk, and a compressed one must fit in a quarter of the memory. A segment that does not start with
// NanoVDB's magic number ends the walk; NanoVDB's reader then reports it.
void checkNanoVDBLayout(const std::string& filename, const FileLoc& loc) {
    const uint64_t size = std::filesystem::file_size(filename);
    const double memoryBytes = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    std::ifstream in(filename, std::ios::binary);
    auto corrupt = [&](const std::string& what) {
        errorAt(loc, describe(filename, "") + " is corrupt: " + what + " (" + std::to_string(size) + " bytes)");
    };
    uint64_t pos = 0;
    while (size - pos >= sizeof(nanovdb::io::Header)) {
        nanovdb::io::Header header;
        in.seekg(std::streamoff(pos));
        in.read(reinterpret_cast<char*>(&header), sizeof(header));
        pos += sizeof(header);
        if (!in || header.magic != NANOVDB_MAGIC_NUMBER) return;
        uint64_t data = 0;  // the segment's grids follow all of its metadata
        for (uint32_t g = 0; g < header.gridCount; ++g) {
            nanovdb::io::MetaData m;
            if (size - pos < sizeof(m)) corrupt("grid " + std::to_string(g) + "'s metadata is cut off");
            in.read(reinterpret_cast<char*>(&m), sizeof(m));
            pos += sizeof(m);
            if (m.nameSize == 0 || m.nameSize > 65536 || m.nameSize > size - pos)
                corrupt("grid " + std::to_string(g) + " has a name of " + std::to_string(m.nameSize) + " bytes");
            std::string name(m.nameSize, '\0');
            in.read(name.data(), std::streamsize(m.nameSize));
            pos += m.nameSize;
            if (!in || name.find('\0') == std::string::npos)
                corrupt("grid " + std::to_string(g) + "'s name does not end");
            const double limit = m.codec == nanovdb::io::Codec::NONE ? double(m.fileSize) : memoryBytes / 4;
            if (m.fileSize > size || double(m.gridSize) > limit)
                corrupt("grid \"" + name.substr(0, name.find('\0')) + "\" claims " + std::to_string(m.gridSize) +
                        " bytes in memory and " + std::to_string(m.fileSize) + " in the file");
            data += m.fileSize;
        }
        if (data > size - pos) corrupt("its grids' data are cut off");
        pos += data;
    }
}

// NanoVDB file: the chosen grid, after checkNanoVDBLayout; then its header and offsets (gridInside), its
// checksum and its structure (NanoVDB's validator) are checked before anything walks it.
nanovdb::GridHandle<nanovdb::HostBuffer> readNanoVDB(const std::string& filename, const std::string& gridName,
                                                     const FileLoc& loc) {
    checkNanoVDBLayout(filename, loc);
    std::vector<std::string> names;
    for (const auto& m : nanovdb::io::readGridMetaData(filename)) names.push_back(m.gridName);
    nanovdb::GridHandle<nanovdb::HostBuffer> handle =
        nanovdb::io::readGrid(filename, chooseGrid(names, filename, gridName, loc));
    if (!gridInside(handle)) errorAt(loc, describe(filename, "") + " is corrupt: its grid points outside itself");
    if (const nanovdb::FloatGrid* grid = handle.grid<float>()) {
        std::string problem = nanovdb::GridValidator<float>::check(*grid, /*detailed=*/true);
        if (!problem.empty())
            errorAt(loc, describe(filename, grid->gridName()) + " is corrupt (NanoVDB: " + problem + ")");
    }
    return handle;
}

// Smallest and largest active value and whether all are finite: the leaves' voxels, and the tiles through the
// grid's min/max statistics when it carries them.
void activeRange(const nanovdb::FloatGrid& grid, float* lo, float* hi, bool* finite) {
    *lo = kInfinity;
    *hi = -kInfinity;
    *finite = true;
    const auto& tree = grid.tree();
    const auto* leaves = tree.getFirstNode<0>();
    for (uint32_t l = 0; l < tree.nodeCount(0); ++l)
        for (uint32_t i = 0; i < 512; ++i) {
            if (!leaves[l].isActive(i)) continue;
            float v = leaves[l].getValue(i);
            if (!std::isfinite(v)) *finite = false;
            *lo = std::min(*lo, v);
            *hi = std::max(*hi, v);
        }
    if (grid.hasMinMax() && grid.activeVoxelCount() > 0) {
        float mn = tree.root().minimum(), mx = tree.root().maximum();
        if (!std::isfinite(mn) || !std::isfinite(mx)) *finite = false;
        *lo = std::min(*lo, mn);
        *hi = std::max(*hi, mx);
    }
}

}  // namespace

DensityGrid::DensityGrid(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DensityGrid::DensityGrid(DensityGrid&&) noexcept = default;
DensityGrid& DensityGrid::operator=(DensityGrid&&) noexcept = default;
DensityGrid::~DensityGrid() = default;

DensityGrid DensityGrid::load(const std::string& filename, const std::string& gridName, const FileLoc& loc) {
    if (!std::ifstream(filename)) errorAt(loc, "cannot open density grid file \"" + filename + "\"");
    auto impl = std::make_unique<Impl>();
    try {
        if (endsWith(filename, ".vdb")) {
            impl->handle = readOpenVDB(filename, gridName, loc);
        } else if (endsWith(filename, ".nvdb")) {
            impl->handle = readNanoVDB(filename, gridName, loc);
        } else {
            errorAt(loc, "density grid file \"" + filename +
                             "\": expected a .vdb (OpenVDB) or .nvdb (NanoVDB) file");
        }
    } catch (const SceneError&) {
        throw;
    } catch (const std::exception& e) {  // openvdb::Exception, std::runtime_error of NanoVDB, std::bad_alloc
        errorAt(loc, "cannot read density grid " + describe(filename, gridName) + ": " + e.what());
    } catch (...) {
        errorAt(loc, "cannot read density grid " + describe(filename, gridName) + ": an unknown library error");
    }
    impl->grid = impl->handle.grid<float>();
    if (!impl->grid) errorAt(loc, describe(filename, gridName) + " is not a float grid");
    impl->name = impl->grid->gridName();
    float lo, hi;
    bool finite;
    activeRange(*impl->grid, &lo, &hi, &finite);
    float background = impl->grid->tree().background();
    if (!finite || !std::isfinite(background))
        errorAt(loc, describe(filename, impl->name) + " holds NaN or infinite densities");
    if (lo < 0 || background < 0)
        errorAt(loc, describe(filename, impl->name) + " holds negative densities (smallest " +
                         std::to_string(std::min(lo, background)) + ")");
    impl->background = background;
    impl->maxValue = impl->grid->activeVoxelCount() > 0 ? std::max(hi, background) : background;
    // Trilinear interpolation reaches one voxel beyond the active voxels' centres (toward the background):
    // the bounds are the index box grown by one voxel, mapped to world space corner by corner.
    if (impl->grid->activeVoxelCount() > 0) {
        const auto& ib = impl->grid->indexBBox();
        for (int c = 0; c < 8; ++c) {
            nanovdb::Vec3f corner(float(c & 1 ? ib.max()[0] + 1 : ib.min()[0] - 1),
                                  float(c & 2 ? ib.max()[1] + 1 : ib.min()[1] - 1),
                                  float(c & 4 ? ib.max()[2] + 1 : ib.min()[2] - 1));
            nanovdb::Vec3f w = impl->grid->indexToWorldF(corner);
            impl->bounds.expand(Point3(w[0], w[1], w[2]));
        }
    }
    return DensityGrid(std::move(impl));
}

const std::string& DensityGrid::name() const { return impl_->name; }

float DensityGrid::density(const Point3& p) const {
    if (!impl_->bounds.inside(p)) return impl_->background;
    nanovdb::Vec3f index = impl_->grid->worldToIndexF(nanovdb::Vec3f(p.x, p.y, p.z));
    auto accessor = impl_->grid->getAccessor();
    return nanovdb::createSampler<1>(accessor)(index);
}

Bounds3 DensityGrid::worldBounds() const { return impl_->bounds; }
float DensityGrid::maxDensity() const { return impl_->maxValue; }
size_t DensityGrid::activeVoxels() const { return size_t(impl_->grid->activeVoxelCount()); }

}  // namespace lc
