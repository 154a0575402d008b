// The project's own PLY reader, for pbrt-v4's "plymesh" files: the header and data forms pbrt-v4 reads through
// rply (ASCII, binary little and big endian; any scalar type), with every malformed input a SceneError.
//
// What is read, with pbrt-v4's names:
//   element vertex: x y z (required, scalars); nx ny nz (normals, used only when all three are there); uv from
//     the first complete pair of u v, s t, texture_u texture_v, texture_s texture_t.
//   element face: vertex_indices (or vertex_index) as a list of 3 or 4 indices; face_indices (a scalar per face,
//     pbrt-v4's per-face index for ptex and face-varying materials) when present.
//   Other elements and properties are skipped, lists by their counts, and their values are still checked.
// What is an error (pbrt-v4 exits with an error on most of these; where it does not, the difference is noted):
//   a missing or unreadable file; no "ply" magic; a header line that is not format/element/property/comment/
//   obj_info/end_header; a format other than ascii, binary_little_endian, binary_big_endian version 1.0; unknown
//   property types; a list count of a float type; no vertex or face element (or two of either), or zero of
//   them; no x, y or z; no vertex_indices list; element counts whose data cannot fit in the file (checked
//   before anything is allocated); data that ends early; ASCII numbers that do not parse or do not fit their
//   type; negative list counts; faces with fewer than 3 or more than 4 vertices (pbrt-v4 skips those with a
//   warning); vertex indices that are negative, not integers or not below the vertex count; positions, normals
//   and uv that are NaN, infinite or beyond the float range (pbrt-v4 keeps them; the host refuses non-finite
//   geometry everywhere, as TriangleMesh::create does).
// Data after the declared elements is ignored, as rply does, with a warning (whitespace after ASCII data is
// not warned about).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/vecmath.h"
#include "host/core/error.h"

namespace lc {

struct PlyMesh {
    std::vector<Point3> P;
    std::vector<Normal3> N;        // empty, or one per vertex
    std::vector<Point2> uv;        // empty, or one per vertex
    std::vector<int> triIndices;   // 3 per triangle face, in file order
    std::vector<int> quadIndices;  // 4 per quad face, in file order, corners as in the file
    std::vector<int> faceIndices;  // empty, or one per face (triangles and quads) in file order
};

// Parses a whole PLY file held in memory. `name` (the file's path) names it in messages, which read
// `plymesh "name": what is wrong (where)`; errors are SceneErrors at loc, warnings are printed at loc.
PlyMesh parsePly(std::string_view bytes, const std::string& name, const FileLoc& loc);

}  // namespace lc
