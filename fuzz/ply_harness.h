// The PLY-reader fuzz harness: host/shapes/ply_reader.h and ply_mesh.h on one input's bytes, then
// TriangleMesh::create on what they return. Shared with tests/parser/test_fuzz_regressions.cpp.
#pragma once

#include <string>

#include "fuzz/parse_harness.h"

namespace lc {

// Reads `bytes` as a PLY file held in memory (readPlyMeshFromMemory, named "fuzz.ply"), then checks what the
// reader promises and throws HarnessInvariantError when a promise breaks: a SceneError names the file; a mesh
// it returns has whole triangles of in-range indices, finite positions, normals and uv, and N and uv either
// empty or one per vertex, so that TriangleMesh::create accepts it without an error. Warnings are silenced.
// Any exception other than SceneError escapes and is a finding.
HarnessResult exercisePlyReader(const std::string& bytes);

}  // namespace lc
