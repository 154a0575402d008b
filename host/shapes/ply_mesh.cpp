#include "host/shapes/ply_mesh.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace lc {

MeshData plyTriangles(PlyMesh&& ply) {
    MeshData out;
    out.P = std::move(ply.P);
    out.N = std::move(ply.N);
    out.uv = std::move(ply.uv);
    out.indices = std::move(ply.triIndices);
    out.indices.reserve(out.indices.size() + ply.quadIndices.size() / 4 * 6);
    for (size_t q = 0; q + 3 < ply.quadIndices.size(); q += 4) {
        const int* c = &ply.quadIndices[q];
        out.indices.insert(out.indices.end(), {c[0], c[1], c[2], c[0], c[2], c[3]});
    }
    return out;
}

MeshData readPlyMeshFromMemory(std::string_view bytes, const std::string& name, const FileLoc& loc) {
    return plyTriangles(parsePly(bytes, name, loc));
}

MeshData readPlyMesh(const std::string& path, const FileLoc& loc) {
    const std::string what = "plymesh \"" + path + "\"";
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) errorAt(loc, what + ": cannot open the file: no such file");
    // Not a directory, FIFO or device (/dev/zero would never end).
    if (!fs::is_regular_file(status)) errorAt(loc, what + ": cannot open the file: not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) errorAt(loc, what + ": cannot open the file: " + std::strerror(errno));
    uintmax_t size = fs::file_size(path, ec);
    if (ec) errorAt(loc, what + ": cannot open the file: " + ec.message());
    std::string data(size_t(size), '\0');
    in.read(data.data(), std::streamsize(size));
    if (in.gcount() != std::streamsize(size)) errorAt(loc, what + ": error reading the file");
    return readPlyMeshFromMemory(data, path, loc);
}

}  // namespace lc
