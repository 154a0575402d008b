// The PLY reader (host/shapes/ply_reader.h, ply_mesh.h): files written here, from code, in every format, read
// back exactly; and a malformed corpus (truncations at every byte and line, lying counts, bad indices, bad face
// sizes, unknown types, junk) in which every file must be a SceneError that names the file, never a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "host/shapes/ply_mesh.h"

using namespace lc;
namespace fs = std::filesystem;

namespace {

// A property: scalar when countType is empty. Rows hold a property's values in order, a list as its count
// followed by its values.
struct Prop {
    std::string type, name, countType;
};
struct Elem {
    std::string name;
    std::vector<Prop> props;
    std::vector<std::vector<double>> rows;
    long long declared = -1;  // the count written in the header (-1: rows.size())
};

void putBinary(std::string* out, const std::string& type, double v, bool bigEndian) {
    unsigned char b[8];
    int n = 0;
    auto store = [&](auto x) {
        n = int(sizeof(x));
        std::memcpy(b, &x, sizeof(x));
    };
    if (type == "char" || type == "int8")
        store(int8_t(v));
    else if (type == "uchar" || type == "uint8")
        store(uint8_t(v));
    else if (type == "short" || type == "int16")
        store(int16_t(v));
    else if (type == "ushort" || type == "uint16")
        store(uint16_t(v));
    else if (type == "int" || type == "int32")
        store(int32_t(v));
    else if (type == "uint" || type == "uint32")
        store(uint32_t(v));
    else if (type == "float" || type == "float32")
        store(float(v));
    else if (type == "double" || type == "float64")
        store(double(v));
    else
        ADD_FAILURE() << "test writer: no type " << type;
    if (bigEndian)
        for (int i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    out->append(reinterpret_cast<char*>(b), size_t(n));
}

void putAscii(std::string* out, const std::string& type, double v) {
    char buf[64];
    if (type == "float" || type == "float32")
        std::snprintf(buf, sizeof(buf), "%.9g", double(float(v)));  // 9 digits: every float exactly
    else if (type == "double" || type == "float64")
        std::snprintf(buf, sizeof(buf), "%.17g", v);
    else
        std::snprintf(buf, sizeof(buf), "%lld", (long long)v);
    *out += buf;
}

// A PLY file of `format` ("ascii", "binary_little_endian", "binary_big_endian") holding `elems`.
std::string writePly(const std::string& format, const std::vector<Elem>& elems, const std::string& eol = "\n") {
    std::string s = "ply" + eol + "format " + format + " 1.0" + eol + "comment written by test_ply_reader" + eol;
    for (const Elem& e : elems) {
        s += "element " + e.name + " " + std::to_string(e.declared >= 0 ? e.declared : (long long)e.rows.size()) +
             eol;
        for (const Prop& p : e.props)
            s += "property " + (p.countType.empty() ? "" : "list " + p.countType + " ") + p.type + " " + p.name +
                 eol;
    }
    s += "end_header" + eol;
    const bool ascii = format == "ascii", big = format == "binary_big_endian";
    for (const Elem& e : elems)
        for (const std::vector<double>& row : e.rows) {
            size_t k = 0;
            std::string line;
            auto put = [&](const std::string& type) {
                if (k >= row.size()) return;  // a short row: a truncated file
                if (ascii) {
                    if (!line.empty()) line += ' ';
                    putAscii(&line, type, row[k]);
                } else {
                    putBinary(&s, type, row[k], big);
                }
                ++k;
            };
            for (const Prop& p : e.props) {
                if (p.countType.empty()) {
                    put(p.type);
                    continue;
                }
                size_t n = k < row.size() && row[k] > 0 ? size_t(row[k]) : 0;  // a negative count has no values
                put(p.countType);
                for (size_t j = 0; j < n; ++j) put(p.type);
            }
            if (ascii) s += line + "\n";
        }
    return s;
}

const char* kFormats[] = {"ascii", "binary_little_endian", "binary_big_endian"};

// Four vertices of a square with awkward float values, optional normals and uv; a triangle and a quad.
std::vector<Elem> squareMesh(bool normals, bool uv, const std::string& countType = "uchar",
                             const std::string& indexType = "int") {
    Elem v{"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}}, {}};
    if (normals) v.props.insert(v.props.end(), {{"float", "nx", ""}, {"float", "ny", ""}, {"float", "nz", ""}});
    if (uv) v.props.insert(v.props.end(), {{"float", "u", ""}, {"float", "v", ""}});
    const float P[4][3] = {{0.1f, -3.25f, 1e-7f}, {12345.678f, 0, -0.f}, {1.f / 3, 2.5e30f, 7}, {-1, 1, FLT_MIN}};
    for (int i = 0; i < 4; ++i) {
        std::vector<double> row(P[i], P[i] + 3);
        if (normals) row.insert(row.end(), {0.f, 0.6f, -0.8f * float(i)});
        if (uv) row.insert(row.end(), {0.25f * float(i), 1.f / float(i + 3)});
        v.rows.push_back(row);
    }
    Elem f{"face", {{indexType, "vertex_indices", countType}}, {{3, 0, 1, 2}, {4, 3, 2, 1, 0}}};
    return {v, f};
}

void expectSquare(const PlyMesh& m, bool normals, bool uv) {
    std::vector<Elem> ref = squareMesh(normals, uv);
    ASSERT_EQ(m.P.size(), 4u);
    ASSERT_EQ(m.N.size(), normals ? 4u : 0u);
    ASSERT_EQ(m.uv.size(), uv ? 4u : 0u);
    for (size_t i = 0; i < 4; ++i) {
        const std::vector<double>& r = ref[0].rows[i];
        EXPECT_EQ(m.P[i], Point3(float(r[0]), float(r[1]), float(r[2]))) << "vertex " << i;
        if (normals) {
            EXPECT_EQ(m.N[i], Normal3(float(r[3]), float(r[4]), float(r[5]))) << "vertex " << i;
        }
        if (uv) {
            EXPECT_EQ(m.uv[i].x, float(r[normals ? 6 : 3]));
            EXPECT_EQ(m.uv[i].y, float(r[normals ? 7 : 4]));
        }
    }
    EXPECT_EQ(m.triIndices, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(m.quadIndices, (std::vector<int>{3, 2, 1, 0}));
    EXPECT_TRUE(m.faceIndices.empty());
}

class PlyFiles : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("lc_ply_" + std::to_string(::getpid()) + "_" +
                                            testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
        setWarningsQuiet(true);
    }
    void TearDown() override {
        setWarningsQuiet(false);
        fs::remove_all(dir_);
    }
    std::string write(const std::string& name, const std::string& bytes) {
        fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
        return p.string();
    }
    PlyMesh parseFile(const std::string& path) {
        std::ifstream in(path, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        return parsePly(bytes, path, loc_);
    }
    // The SceneError message of reading `bytes` from a file `name`; it must be at loc_ and name the file.
    std::string errorOf(const std::string& name, const std::string& bytes) {
        std::string path = write(name, bytes);
        try {
            readPlyMesh(path, loc_);
        } catch (const SceneError& e) {
            EXPECT_EQ(e.location().file, loc_.file);
            EXPECT_EQ(e.location().line, loc_.line);
            EXPECT_NE(e.message().find("plymesh \"" + path + "\": "), std::string::npos) << e.message();
            return e.message();
        }
        ADD_FAILURE() << name << ": no error";
        return "";
    }
    void expectError(const std::string& name, const std::string& bytes, const std::string& text) {
        std::string msg = errorOf(name, bytes);
        EXPECT_NE(msg.find(text), std::string::npos) << name << ": expected \"" << text << "\" in: " << msg;
    }
    fs::path dir_;
    FileLoc loc_{"scene.pbrt", 7, 3};
};

}  // namespace

TEST_F(PlyFiles, EveryFormatWithAndWithoutNormalsAndUVReadsBackExactly) {
    for (const char* format : kFormats)
        for (bool normals : {false, true})
            for (bool uv : {false, true}) {
                SCOPED_TRACE(std::string(format) + (normals ? " N" : "") + (uv ? " uv" : ""));
                expectSquare(parseFile(write("square.ply", writePly(format, squareMesh(normals, uv)))), normals,
                             uv);
            }
}

TEST_F(PlyFiles, EveryScalarTypeAndSpellingForPositionsCountsAndIndices) {
    const char* types[] = {"char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
                           "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
    for (const char* format : kFormats)
        for (const char* t : types) {
            SCOPED_TRACE(std::string(format) + " " + t);
            Elem v{"vertex", {{t, "x", ""}, {t, "y", ""}, {t, "z", ""}}, {{0, 1, 2}, {100, 0, 3}, {0, 127, 5}}};
            std::string integer =
                std::string(t).find("float") == std::string::npos && t != std::string("double") ? t : "int";
            Elem f{"face", {{integer, "vertex_indices", integer}}, {{3, 2, 0, 1}}};
            PlyMesh m = parseFile(write("types.ply", writePly(format, {v, f})));
            ASSERT_EQ(m.P.size(), 3u);
            EXPECT_EQ(m.P[1], Point3(100, 0, 3));
            EXPECT_EQ(m.P[2], Point3(0, 127, 5));
            EXPECT_EQ(m.triIndices, (std::vector<int>{2, 0, 1}));
        }
    // Values that need the type's full range, in both byte orders.
    for (const char* format : kFormats) {
        Elem v{"vertex", {{"short", "x", ""}, {"ushort", "y", ""}, {"double", "z", ""}}, {}};
        v.rows = {{-32768, 65535, 0.1}, {32767, 0, -1e300 / 1e270}, {-1, 1, 3}};
        Elem f{"face", {{"uint", "vertex_indices", "ushort"}}, {{3, 0, 1, 2}}};
        PlyMesh m = parseFile(write("range.ply", writePly(format, {v, f})));
        EXPECT_EQ(m.P[0], Point3(-32768, 65535, 0.1f)) << format;
        EXPECT_EQ(m.P[1], Point3(32767, 0, float(-1e300 / 1e270))) << format;
    }
}

TEST_F(PlyFiles, QuadsSplitAlongPbrtV4sDiagonalAfterTheTriangles) {
    for (const char* format : kFormats) {
        MeshData d = readPlyMesh(write("quads.ply", writePly(format, squareMesh(true, true))), loc_);
        EXPECT_EQ(d.indices, (std::vector<int>{0, 1, 2, 3, 2, 1, 3, 1, 0})) << format;  // quad 3 2 1 0: 321, 310
        EXPECT_EQ(d.P.size(), 4u);
        EXPECT_EQ(d.N.size(), 4u);
        EXPECT_EQ(d.uv.size(), 4u);
    }
    // Faces keep their order within triangles and within quads.
    Elem v{"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}}, {}};
    for (int i = 0; i < 6; ++i) v.rows.push_back({double(i), double(i * i), 0});
    Elem f{"face",
           {{"int", "vertex_indices", "uchar"}},
           {{4, 0, 1, 2, 3}, {3, 5, 4, 3}, {4, 2, 3, 4, 5}, {3, 0, 2, 4}}};
    MeshData d = readPlyMesh(write("order.ply", writePly("ascii", {v, f})), loc_);
    EXPECT_EQ(d.indices, (std::vector<int>{5, 4, 3, 0, 2, 4, 0, 1, 2, 0, 2, 3, 2, 3, 4, 2, 4, 5}));
}

TEST_F(PlyFiles, ListCountTypesAndIndexTypes) {
    for (const char* format : kFormats)
        for (const char* count : {"uchar", "char", "ushort", "short", "int", "uint", "uint8", "int32"})
            for (const char* index : {"int", "uint", "ushort", "uchar", "int32", "uint32"}) {
                SCOPED_TRACE(std::string(format) + " " + count + " " + index);
                expectSquare(
                    parseFile(write("lists.ply", writePly(format, squareMesh(false, true, count, index)))), false,
                    true);
            }
}

TEST_F(PlyFiles, UnknownElementsAndPropertiesAreSkippedInEveryFormat) {
    for (const char* format : kFormats) {
        SCOPED_TRACE(format);
        std::vector<Elem> mesh = squareMesh(true, true);
        Elem& v = mesh[0];
        // Extra vertex properties before, between and after the known ones, lists among them.
        v.props.insert(v.props.begin(), {"double", "confidence", ""});
        v.props.insert(v.props.begin() + 2, {"float", "junk", "uchar"});
        v.props.push_back({"uchar", "red", ""});
        v.props.push_back({"short", "tags", "int"});
        for (size_t i = 0; i < v.rows.size(); ++i) {
            std::vector<double>& r = v.rows[i];
            r.insert(r.begin(), 0.5 * double(i));
            std::vector<double> junk = {double(i)};  // i values
            for (size_t k = 0; k < i; ++k) junk.push_back(1.5 + double(k));
            r.insert(r.begin() + 2, junk.begin(), junk.end());
            r.insert(r.end(), {200, 2, -7, 300});
        }
        Elem& f = mesh[1];
        f.props.insert(f.props.begin(), {"uchar", "flags", ""});
        f.props.push_back({"float", "texcoord", "uchar"});
        f.rows = {{1, 3, 0, 1, 2, 6, 0, 0, 1, 0, 1, 1}, {2, 4, 3, 2, 1, 0, 0}};
        Elem edge{"edge",
                  {{"int", "vertex1", ""}, {"int", "vertex2", ""}, {"double", "w", "uint"}},
                  {{0, 1, 0}, {1, 2, 2, 0.5, 0.25}}};
        Elem empty{"material", {}, {}};
        empty.declared = 1000000000;  // no properties: nothing to read, however many
        Elem after{"camera", {{"float", "view_px", ""}, {"int", "list", "int"}}, {{1.5, 3, 7, 8, 9}}};
        mesh.insert(mesh.begin(), edge);
        mesh.insert(mesh.begin() + 2, empty);
        mesh.push_back(after);
        int warnings = warningCount();
        expectSquare(parseFile(write("extra.ply", writePly(format, mesh))), true, true);
        EXPECT_EQ(warningCount(), warnings);  // nothing left over
    }
}

TEST_F(PlyFiles, FaceIndicesAreReadAndVertexIndexIsAnAlias) {
    for (const char* format : kFormats) {
        std::vector<Elem> mesh = squareMesh(false, false);
        mesh[1].props = {{"int", "vertex_index", "uchar"}, {"int", "face_indices", ""}};
        mesh[1].rows = {{3, 0, 1, 2, 17}, {4, 3, 2, 1, 0, -4}};
        PlyMesh m = parseFile(write("fi.ply", writePly(format, mesh)));
        EXPECT_EQ(m.faceIndices, (std::vector<int>{17, -4})) << format;
        EXPECT_EQ(m.triIndices, (std::vector<int>{0, 1, 2}));
        EXPECT_EQ(m.quadIndices, (std::vector<int>{3, 2, 1, 0}));
    }
    // A face_indices list is not pbrt-v4's per-face index: skipped.
    std::vector<Elem> mesh = squareMesh(false, false);
    mesh[1].props.push_back({"int", "face_indices", "uchar"});
    mesh[1].rows = {{3, 0, 1, 2, 2, 5, 6}, {4, 3, 2, 1, 0, 0}};
    PlyMesh m = parseFile(write("filist.ply", writePly("binary_little_endian", mesh)));
    EXPECT_TRUE(m.faceIndices.empty());
    EXPECT_EQ(m.quadIndices, (std::vector<int>{3, 2, 1, 0}));
}

TEST_F(PlyFiles, UVNamesNormalsNeedAllThree) {
    const char* pairs[][2] = {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
    for (auto& uv : pairs) {
        Elem v{"vertex",
               {{"float", "x", ""},
                {"float", "y", ""},
                {"float", "z", ""},
                {"float", uv[0], ""},
                {"float", uv[1], ""}},
               {}};
        v.rows = {{0, 0, 0, 0.1, 0.2}, {1, 0, 0, 0.3, 0.4}, {0, 1, 0, 0.5, 0.6}};
        Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{3, 0, 1, 2}}};
        PlyMesh m = parseFile(write("uv.ply", writePly("ascii", {v, f})));
        ASSERT_EQ(m.uv.size(), 3u) << uv[0];
        EXPECT_EQ(m.uv[2].x, 0.5f);
        EXPECT_EQ(m.uv[2].y, 0.6f);
    }
    // u v win over s t; a lone "u" or two of three normal components are not used.
    Elem v{"vertex",
           {{"float", "x", ""},
            {"float", "y", ""},
            {"float", "z", ""},
            {"float", "s", ""},
            {"float", "t", ""},
            {"float", "u", ""},
            {"float", "v", ""},
            {"float", "nx", ""},
            {"float", "nz", ""}},
           {}};
    v.rows = {{0, 0, 0, 9, 9, 0.1, 0.2, 1, 1}, {1, 0, 0, 9, 9, 0.3, 0.4, 1, 1}, {0, 1, 0, 9, 9, 0.5, 0.6, 1, 1}};
    Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{3, 0, 1, 2}}};
    PlyMesh m = parseFile(write("uvpriority.ply", writePly("binary_big_endian", {v, f})));
    ASSERT_EQ(m.uv.size(), 3u);
    EXPECT_EQ(m.uv[1].x, 0.3f);
    EXPECT_EQ(m.uv[1].y, 0.4f);
    EXPECT_TRUE(m.N.empty());
    v.props[5].name = "w";
    m = parseFile(write("uvlone.ply", writePly("ascii", {v, f})));
    EXPECT_EQ(m.uv[1].x, 9.f);  // "v" alone: the s t pair
}

TEST_F(PlyFiles, CrLfHeadersAsciiAndBinary) {
    for (const char* format : kFormats)
        expectSquare(parseFile(write("crlf.ply", writePly(format, squareMesh(true, false), "\r\n"))), true, false);
}

// The shape of the pbrt-v4 scene's PLY that made Assimp abort (TriangulateProcess.cpp: numOut != mNumFaces):
// 25,216 triangles, x y z nx ny nz u v as float, faces as list uint8 int, no repeated indices in a face.
TEST_F(PlyFiles, TheFileThatAbortedAssimpReadsBackExactly) {
    const int nx = 197, ny = 64;  // 2 x 197 x 64 = 25,216 triangles on 198 x 65 vertices
    Elem v{"vertex",
           {{"float", "x", ""},
            {"float", "y", ""},
            {"float", "z", ""},
            {"float", "nx", ""},
            {"float", "ny", ""},
            {"float", "nz", ""},
            {"float", "u", ""},
            {"float", "v", ""}},
           {}};
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            float x = float(i) / nx, y = float(j) / ny, z = 0.1f * std::sin(7 * x) * std::cos(5 * y);
            float n[3] = {-0.7f * std::cos(7 * x) * std::cos(5 * y), 0.5f * std::sin(7 * x) * std::sin(5 * y), 1};
            v.rows.push_back({x, y, z, n[0], n[1], n[2], x, 1 - y});
        }
    Elem f{"face", {{"int", "vertex_indices", "uint8"}}, {}};
    auto at = [&](int i, int j) { return double(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            f.rows.push_back({3, at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            f.rows.push_back({3, at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    ASSERT_EQ(f.rows.size(), 25216u);
    std::string path = write("killer.ply", writePly("binary_little_endian", {v, f}));
    MeshData d = readPlyMesh(path, loc_);
    ASSERT_EQ(d.P.size(), v.rows.size());
    ASSERT_EQ(d.N.size(), v.rows.size());
    ASSERT_EQ(d.uv.size(), v.rows.size());
    ASSERT_EQ(d.indices.size(), 3 * f.rows.size());
    size_t wrong = 0;
    for (size_t i = 0; i < v.rows.size(); ++i) {
        const std::vector<double>& r = v.rows[i];
        wrong += d.P[i] != Point3(float(r[0]), float(r[1]), float(r[2])) ||
                 d.N[i] != Normal3(float(r[3]), float(r[4]), float(r[5])) || d.uv[i].x != float(r[6]) ||
                 d.uv[i].y != float(r[7]);
    }
    for (size_t t = 0; t < f.rows.size(); ++t)
        for (int k = 0; k < 3; ++k) wrong += d.indices[3 * t + size_t(k)] != int(f.rows[t][size_t(k) + 1]);
    EXPECT_EQ(wrong, 0u);
    auto mesh = TriangleMesh::create(d, Transform(), false, MeshLocations::at(loc_), "plymesh");
    ASSERT_TRUE(mesh);
    EXPECT_EQ(mesh->primitiveCount(), 25216u);
}

// --- The malformed corpus: every file a SceneError at the Shape's location that names the file. ---

TEST_F(PlyFiles, MissingUnreadableAndNotPly) {
    std::string missing = (dir_ / "missing.ply").string();
    try {
        readPlyMesh(missing, loc_);
        ADD_FAILURE() << "no error for a missing file";
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find(missing), std::string::npos) << e.message();
        EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.message();
        EXPECT_EQ(e.location().line, 7);
    }
    try {
        readPlyMesh(dir_.string(), loc_);  // a directory
        ADD_FAILURE() << "no error for a directory";
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find("not a regular file"), std::string::npos) << e.message();
    }
    expectError("empty.ply", "", "not a PLY file");
    expectError("text.ply", "this is not a mesh\n", "not a PLY file");
    expectError("magic.ply", "plyx\nformat ascii 1.0\nend_header\n", "not a PLY file");
    expectError("noeol.ply", "ply", "truncated header");
    expectError("obj.ply", "v 0 0 0\nv 1 0 0\nf 1 2 3\n", "not a PLY file");
}

TEST_F(PlyFiles, BadHeaders) {
    const std::string v3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string f1 = "element face 1\nproperty list uchar int vertex_indices\n";
    const std::string data = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    auto ascii = [&](const std::string& body) { return "ply\nformat ascii 1.0\n" + body + "end_header\n" + data; };
    expectError("format.ply", "ply\nformat binary_middle_endian 1.0\n" + v3 + f1 + "end_header\n",
                "unknown format");
    expectError("version.ply", "ply\nformat ascii 2.0\n" + v3 + f1 + "end_header\n" + data, "version");
    expectError("noformat.ply", "ply\n" + v3 + f1 + "end_header\n" + data, "before the \"format\" line");
    expectError("noformat2.ply", "ply\ncomment x\nend_header\n", "no \"format\" line");
    expectError("twoformats.ply", ascii("format ascii 1.0\n" + v3 + f1), "second \"format\"");
    expectError("early.ply", "ply\nformat ascii 1.0\nproperty float x\n" + v3 + f1 + "end_header\n", "before any");
    expectError("keyword.ply", ascii(v3 + f1 + "texture foo.png\n"), "unexpected header line \"texture foo.png\"");
    expectError("element.ply", ascii("element vertex\n" + v3 + f1), "bad element line");
    expectError("negcount.ply", ascii("element vertex -3\n" + f1), "bad element line");
    expectError("bigcount.ply", ascii("element vertex 18446744073709551616\n" + f1), "bad element line");
    expectError("junkcount.ply", ascii("element vertex 3x\n" + f1), "bad element line");
    expectError("property.ply", ascii(v3 + "property float\n" + f1), "bad property line");
    expectError("listline.ply", ascii(v3 + "element face 1\nproperty list uchar vertex_indices\n"),
                "bad property line");
    for (const char* t : {"float16", "int64", "uint64", "string", "half", "Float", "long"}) {
        expectError(std::string("type_") + t + ".ply", ascii(v3 + "property " + t + " w\n" + f1),
                    "unknown property type \"" + std::string(t) + "\"");
        expectError(std::string("ltype_") + t + ".ply",
                    ascii(v3 + "element face 1\nproperty list uchar " + t + " vertex_indices\n"),
                    "unknown property type \"" + std::string(t) + "\"");
        expectError(std::string("ctype_") + t + ".ply",
                    ascii(v3 + "element face 1\nproperty list " + t + " int vertex_indices\n"),
                    "unknown list count type \"" + std::string(t) + "\"");
    }
    for (const char* t : {"float", "double", "float32", "float64"})
        expectError(std::string("fcount_") + t + ".ply",
                    ascii(v3 + "element face 1\nproperty list " + t + " int vertex_indices\n"),
                    "must be an integer type");
    expectError("dupprop.ply", ascii(v3 + "property float x\n" + f1), "two properties \"x\"");
    expectError("novertex.ply", ascii(f1), "no \"vertex\" element");
    expectError("noface.ply", ascii(v3), "no \"face\" element");
    expectError("twovertex.ply", ascii(v3 + f1 + v3), "two \"vertex\" elements");
    expectError("zerovertices.ply",
                ascii("element vertex 0\nproperty float x\nproperty float y\nproperty float z\n" + f1),
                "declares no vertices");
    expectError("zerofaces.ply", ascii(v3 + "element face 0\nproperty list uchar int vertex_indices\n"),
                "declares no faces");
    expectError("noz.ply", ascii("element vertex 3\nproperty float x\nproperty float y\nproperty float w\n" + f1),
                "no scalar property \"z\"");
    expectError("xlist.ply",
                ascii("element vertex 3\nproperty list uchar float x\nproperty float y\nproperty float z\n" + f1),
                "no scalar property \"x\"");
    expectError("noindices.ply", ascii(v3 + "element face 1\nproperty list uchar int corners\n"),
                "no list property \"vertex_indices\"");
    expectError("scalarindices.ply", ascii(v3 + "element face 1\nproperty int vertex_indices\n"),
                "no list property \"vertex_indices\"");
    expectError("toomany.ply",
                ascii("element vertex 2147483648\nproperty float x\nproperty float y\nproperty float z\n" + f1),
                "32-bit indices");
}

// Counts far beyond the file's size fail before anything is allocated (reserving 2^31 - 1 vertices of 12 bytes
// would take 24 GiB; under fuzz_ply_reader's 1 GB allocation limit such a reserve() is itself a finding).
TEST_F(PlyFiles, AbsurdCountsFailFastAgainstTheFileSize) {
    const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
    for (const char* format : kFormats) {
        std::string header = std::string("ply\nformat ") + format + " 1.0\n";
        expectError(
            std::string("v_") + format + ".ply",
            header + "element vertex 2147483647\n" + xyz +
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 1 0 0 0 1 0 3 0 1 2\n",
            "counts are wrong");
        expectError(std::string("f_") + format + ".ply",
                    header + "element vertex 3\n" + xyz +
                        "element face 18446744073709551615\nproperty list uchar int vertex_indices\nend_header\n" +
                        std::string(60, '1'),
                    "18446744073709551615 faces");
        expectError(
            std::string("e_") + format + ".ply",
            header + "element vertex 3\n" + xyz + "element face 1\nproperty list uchar int vertex_indices\n" +
                "element junk 4294967296\nproperty list uint double stuff\nend_header\n" + std::string(60, '1'),
            "counts are wrong");
    }
    // A huge list count of a skipped list is refused against what is left, before its values are read.
    Elem v{"vertex", {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}, {"double", "junk", "uint"}}, {}};
    v.rows = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 4000000000.0}};
    Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{3, 0, 1, 2}}};
    for (const char* format : kFormats)
        expectError(std::string("list_") + format + ".ply", writePly(format, {v, f}), "truncated data");
}

TEST_F(PlyFiles, TruncatedAtEveryByteOfABinaryFile) {
    for (const char* format : {"binary_little_endian", "binary_big_endian"}) {
        std::vector<Elem> mesh = squareMesh(true, true);
        mesh[1].props.push_back({"int", "face_indices", ""});
        mesh[1].rows = {{3, 0, 1, 2, 5}, {4, 3, 2, 1, 0, 6}};
        const std::string full = writePly(format, mesh);
        parsePly(full, "full.ply", loc_);  // the whole file is fine
        const size_t headerEnd = full.find("end_header\n") + 11;
        int header = 0, data = 0;
        for (size_t n = 0; n < full.size(); ++n) {
            std::string msg = errorOf("cut.ply", full.substr(0, n));
            bool ok = msg.find(n < headerEnd ? "header" : "truncated") != std::string::npos ||
                      (n < 4 && msg.find("not a PLY file") != std::string::npos);
            EXPECT_TRUE(ok) << format << " cut at " << n << ": " << msg;
            (n < headerEnd ? header : data) += 1;
        }
        EXPECT_EQ(header, int(headerEnd));
        EXPECT_EQ(data, int(full.size() - headerEnd));  // vertex data and face data, every byte
    }
}

TEST_F(PlyFiles, TruncatedAtEveryLineOfAnAsciiFile) {
    const std::string full = writePly("ascii", squareMesh(true, true));
    std::vector<size_t> ends;  // after each line
    for (size_t i = 0; i < full.size(); ++i)
        if (full[i] == '\n') ends.push_back(i + 1);
    ASSERT_EQ(ends.back(), full.size());
    for (size_t k = 0; k + 1 < ends.size(); ++k) {
        std::string msg = errorOf("cut.ply", full.substr(0, ends[k]));
        EXPECT_NE(msg.find("truncated"), std::string::npos) << "cut after line " << k + 1 << ": " << msg;
        // Cut after the next line's first character: the header is truncated, or the data ends, or a number
        // is cut to something that is not one ("-" of "-1").
        msg = errorOf("cutmid.ply", full.substr(0, ends[k] + 1));
        bool ok = msg.find("truncated") != std::string::npos || msg.find("bad number \"-\"") != std::string::npos;
        EXPECT_TRUE(ok) << "line " << k + 2 << ": " << msg;
    }
}

TEST_F(PlyFiles, CountsThatLie) {
    for (const char* format : kFormats) {
        SCOPED_TRACE(format);
        std::vector<Elem> mesh = squareMesh(false, false);
        // One vertex more than there is: the first face's bytes become the fifth vertex, and the face element
        // starts inside them (ASCII: "3 0 1" is the vertex, the face has "2" vertices; little endian: the face
        // count is the last byte of int32 2, 0; big endian: its last byte, 2).
        mesh[0].declared = 5;
        const std::string format_s = format;
        std::string msg = errorOf("morev.ply", writePly(format, mesh));
        EXPECT_NE(msg.find(format_s == "binary_little_endian" ? "face 0 has 0 vertices" : "face 0 has 2 vertices"),
                  std::string::npos)
            << msg;
        mesh = squareMesh(false, false);
        mesh[1].declared = 3;  // one face more than there is
        EXPECT_NE(errorOf("moref.ply", writePly(format, mesh)).find("truncated"), std::string::npos);
        // One face fewer than there is: the rest is ignored with a warning, as rply ignores it.
        mesh = squareMesh(false, false);
        mesh[1].declared = 1;
        int warnings = warningCount();
        PlyMesh m = parseFile(write("fewerf.ply", writePly(format, mesh)));
        EXPECT_EQ(m.triIndices, (std::vector<int>{0, 1, 2}));
        EXPECT_TRUE(m.quadIndices.empty());
        EXPECT_EQ(warningCount(), warnings + 1);
    }
    // One vertex fewer than there is: in ASCII the fourth vertex "-1 1 1.17549435e-38" is read as a face whose
    // uchar count is -1.
    std::vector<Elem> mesh = squareMesh(false, false);
    mesh[0].declared = 3;
    expectError("fewerv.ply", writePly("ascii", mesh), "bad number \"-1\" for a uchar value in face 0 of 2");
    // In binary the fourth vertex's first byte is read as a face's count: 0 (x = -1.0f is 00 00 80 bf).
    expectError("fewerv.ply", writePly("binary_little_endian", mesh), "face 0 has 0 vertices");
    // Trailing whitespace is fine and silent; trailing junk in ASCII and trailing bytes in binary warn.
    int warnings = warningCount();
    parseFile(write("ws.ply", writePly("ascii", squareMesh(false, false)) + "\n \r\n\t\n"));
    EXPECT_EQ(warningCount(), warnings);
    parseFile(write("junk.ply", writePly("ascii", squareMesh(false, false)) + "3 0 1 2\n"));
    EXPECT_EQ(warningCount(), warnings + 1);
    parseFile(write("bjunk.ply", writePly("binary_big_endian", squareMesh(false, false)) + "\n"));
    EXPECT_EQ(warningCount(), warnings + 2);
}

TEST_F(PlyFiles, IndicesOutOfRangeNegativeOrNotIntegers) {
    for (const char* format : kFormats) {
        SCOPED_TRACE(format);
        for (double bad : {4.0, 5.0, -1.0, -2147483648.0, 2147483647.0}) {
            std::vector<Elem> mesh = squareMesh(false, false);
            mesh[1].rows[1][3] = bad;
            std::string msg = errorOf("range.ply", writePly(format, mesh));
            char text[64];
            std::snprintf(text, sizeof(text), "vertex index %.9g of face 1 out of range [0, 4)", bad);
            EXPECT_NE(msg.find(text), std::string::npos) << msg;
        }
        std::vector<Elem> mesh = squareMesh(false, false, "uchar", "uint");
        mesh[1].rows[0][1] = 4294967295.0;
        EXPECT_NE(errorOf("uint.ply", writePly(format, mesh)).find("vertex index 4.2949673e+09"),
                  std::string::npos);
        mesh = squareMesh(false, false, "uchar", "float");
        mesh[1].rows[0][2] = 1.5;
        EXPECT_NE(errorOf("float.ply", writePly(format, mesh)).find("vertex index 1.5 of face 0"),
                  std::string::npos);
        mesh[1].rows[0][2] = 1;  // integral float indices are fine
        EXPECT_EQ(parseFile(write("float.ply", writePly(format, mesh))).triIndices, (std::vector<int>{0, 1, 2}));
    }
}

TEST_F(PlyFiles, FacesOfZeroOneTwoFiveAndMoreVertices) {
    for (const char* format : kFormats)
        for (int n : {0, 1, 2, 5, 6, 255}) {
            std::vector<Elem> mesh = squareMesh(false, false);
            std::vector<double> face = {double(n)};
            for (int k = 0; k < n; ++k) face.push_back(k % 4);
            mesh[1].rows.insert(mesh[1].rows.begin() + 1, face);
            std::string msg = errorOf("sizes.ply", writePly(format, mesh));
            EXPECT_NE(msg.find("face 1 has " + std::to_string(n) + " vertices; only triangles and quads"),
                      std::string::npos)
                << format << ": " << msg;
        }
    // A negative count (signed count type).
    for (const char* format : kFormats) {
        std::vector<Elem> mesh = squareMesh(false, false, "char");
        mesh[1].rows[0] = {-3, 0, 1, 2};
        EXPECT_NE(errorOf("negative.ply", writePly(format, mesh)).find("negative list length -3"),
                  std::string::npos);
    }
}

TEST_F(PlyFiles, NonFiniteOrOutOfRangeGeometry) {
    const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
    for (const char* format : kFormats)
        for (size_t column : {size_t(0), size_t(2), size_t(4), size_t(6)})  // x, z, ny, u
            for (double bad : {nan, inf, -inf, 1e39}) {
                std::vector<Elem> mesh = squareMesh(true, true);
                for (Prop& p : mesh[0].props) p.type = "double";  // 1e39 is beyond float
                mesh[0].rows[2][column] = bad;
                std::string msg = errorOf("nan.ply", writePly(format, mesh));
                EXPECT_NE(msg.find("vertex 2: \"" + mesh[0].props[column].name + "\" is "), std::string::npos)
                    << format << ": " << msg;
                EXPECT_NE(msg.find("must be finite floats"), std::string::npos) << msg;
            }
    // A NaN in a skipped property is no concern.
    std::vector<Elem> mesh = squareMesh(false, false);
    mesh[0].props.push_back({"float", "quality", ""});
    for (auto& r : mesh[0].rows) r.push_back(std::nan(""));
    EXPECT_EQ(parseFile(write("skipnan.ply", writePly("binary_little_endian", mesh))).P.size(), 4u);
}

TEST_F(PlyFiles, AsciiJunk) {
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\nend_header\n";
    struct Case {
        const char *data, *text;
    } cases[] = {
        {"0 0 0\n1 0 zero\n0 1 0\n3 0 1 2 0\n",
         "bad number \"zero\" for a float value in vertex 1 of 3, at line 12"},
        {"0 0 0\n1 0 0.5.5\n0 1 0\n3 0 1 2 0\n", "bad number \"0.5.5\""},
        {"0 0 0\n1 0 1.0abc\n0 1 0\n3 0 1 2 0\n", "bad number \"1.0abc\""},
        {"0 0 0\n1 0 0x10\n0 1 0\n3 0 1 2 0\n", "bad number \"0x10\""},
        {"0 0 0\n1 0 --1\n0 1 0\n3 0 1 2 0\n", "bad number \"--1\""},
        {"0 0 0\n1 0 +-1\n0 1 0\n3 0 1 2 0\n", "bad number \"+-1\""},
        {"0 0 0\n1 0 1e999\n0 1 0\n3 0 1 2 0\n", "bad number \"1e999\""},
        {"0 0 0\n1 0 0\n0 1 0\n3.0 0 1 2 0\n", "bad number \"3.0\" for a uchar value in face 0 of 1, at line 14"},
        {"0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2 0\n", "bad number \"1.5\" for a int value"},
        {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2 256\n", "bad number \"256\" for a uchar value"},
        {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2 -1\n", "bad number \"-1\" for a uchar value"},
        {"0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999\n", "bad number \"99999999999\" for a int value"},
        {"0 0 0\n1 0 0\n0 1 0\n3 0 1 2 \x01\x02\n", "bad number \"??\""},
        {"0 0 0\n1 0 0\n0 1 nan\n3 0 1 2 0\n", "\"z\" is nan"},
        {"0 0 0\n1 0 0\n0 1 -inf\n3 0 1 2 0\n", "\"z\" is -inf"},
        {"0 0 0\n1 0 0\n0 1 1e39\n3 0 1 2 0\n", "\"z\" is 1e+39"},
        {"0 0 0\n1 0 0\n0 1 0\n3 0 1 3 0\n",
         "vertex index 3 of face 0 out of range [0, 3) (face 0 of 1, at line 14)"},
    };
    for (const Case& c : cases) expectError("junk.ply", head + c.data, c.text);
    // Leading '+' and exponents are numbers; elements need not sit one to a line.
    PlyMesh m = parseFile(write("plus.ply", head + "+0 0 0 1e0 0 0\n0 +1 0 3\n0\n1 2 +7\n"));
    EXPECT_EQ(m.P[1], Point3(1, 0, 0));
    EXPECT_EQ(m.P[2], Point3(0, 1, 0));
    EXPECT_EQ(m.triIndices, (std::vector<int>{0, 1, 2}));
}
