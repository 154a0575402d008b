#include "fuzz/ply_harness.h"

#include <cmath>

#include "host/shapes/ply_mesh.h"

namespace lc {

namespace {

void require(bool promise, const std::string& what) {
    if (!promise) throw HarnessInvariantError("PLY harness: " + what);
}

void checkMesh(const MeshData& d) {
    const size_t nP = d.P.size();
    require(nP > 0, "a mesh without vertices was returned");
    require(d.indices.size() % 3 == 0 && !d.indices.empty(), "the indices are not whole triangles");
    for (int i : d.indices) require(i >= 0 && size_t(i) < nP, "index " + std::to_string(i) + " out of range");
    require(d.N.empty() || d.N.size() == nP, "normals not one per vertex");
    require(d.uv.empty() || d.uv.size() == nP, "uv not one per vertex");
    for (const Point3& p : d.P) require(isFinite(p), "a non-finite position");
    for (const Normal3& n : d.N) require(isFinite(n), "a non-finite normal");
    for (const Point2& uv : d.uv) require(std::isfinite(uv.x) && std::isfinite(uv.y), "a non-finite uv");
}

}  // namespace

HarnessResult exercisePlyReader(const std::string& bytes) {
    setWarningsQuiet(true);
    const FileLoc loc{"fuzz.pbrt", 1, 1};
    HarnessResult r;
    MeshData d;
    try {
        d = readPlyMeshFromMemory(bytes, "fuzz.ply", loc);
    } catch (const SceneError& e) {
        require(e.message().rfind("plymesh \"fuzz.ply\": ", 0) == 0,
                "an error that does not name the file: " + e.message());
        require(e.location().file == loc.file && e.location().line == loc.line, "an error at another location");
        r.sceneError = true;
        r.message = e.what();
        return r;
    }
    checkMesh(d);
    r.triangles = int(d.indices.size() / 3);
    try {
        TriangleMesh::create(std::move(d), Transform(), false, MeshLocations::at(loc), "plymesh");
    } catch (const SceneError& e) {
        require(false, std::string("TriangleMesh::create refused what the reader returned: ") + e.what());
    }
    return r;
}

}  // namespace lc
