// PLY meshes (pbrt-v4 "plymesh"), read by the project's own reader (host/shapes/ply_reader.h).
#pragma once

#include <string>
#include <string_view>

#include "host/shapes/ply_reader.h"
#include "host/shapes/triangle_mesh.h"

namespace lc {

// Reads an ASCII or binary PLY file into object-space mesh data: positions, and normals ("nx ny nz") and uv
// when the file has them (ply_reader.h lists what is read and what is an error). Every malformed, truncated or
// unreadable file is a SceneError at `loc` naming the file, never a crash.
//
// Quads: pbrt-v4's CPU path makes a bilinear patch of each PLY quad (corners 0 1 3 2 as p00 p10 p01 p11); its
// GPU path (TriQuadMesh::ConvertToOnlyTriangles) splits it into triangles (0 1 2) and (0 2 3), which is what
// happens here. The diagonal is the one pbrt-v4's patch tessellates along, so planar quads cover the same
// surface; a non-planar quad is two flat triangles instead of a curved patch, and a quad without uv in the file
// gets the triangles' default uv instead of the patch's (u, v). (The host's bilinearmesh tessellation would make
// up to 128 triangles of each non-parallelogram quad.) The quads' triangles follow all triangle faces, each
// part in file order, as pbrt-v4 orders its triangle and patch meshes. "face_indices" are read and checked but
// not used: the host has no per-face data (nor does it use trianglemesh's "faceIndices").
MeshData readPlyMesh(const std::string& path, const FileLoc& loc);

// The same for a file's bytes held in memory; `name` names it in messages (the fuzz target's entry).
MeshData readPlyMeshFromMemory(std::string_view bytes, const std::string& name, const FileLoc& loc);

// The triangles of a parsed PLY file, quads split as described above.
MeshData plyTriangles(PlyMesh&& ply);

}  // namespace lc
