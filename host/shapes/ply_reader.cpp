#include "host/shapes/ply_reader.h"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <initializer_list>

namespace lc {

namespace {

enum class Format { Ascii, BinaryLE, BinaryBE };

enum class Type : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct TypeInfo {
    const char *name, *alias;
    int size;
    bool isFloat;
    double lo, hi;  // range of the integer types
};
constexpr TypeInfo kTypes[] = {
    {"char", "int8", 1, false, -128.0, 127.0},
    {"uchar", "uint8", 1, false, 0.0, 255.0},
    {"short", "int16", 2, false, -32768.0, 32767.0},
    {"ushort", "uint16", 2, false, 0.0, 65535.0},
    {"int", "int32", 4, false, -2147483648.0, 2147483647.0},
    {"uint", "uint32", 4, false, 0.0, 4294967295.0},
    {"float", "float32", 4, true, 0.0, 0.0},
    {"double", "float64", 8, true, 0.0, 0.0},
};
const TypeInfo& info(Type t) { return kTypes[int(t)]; }

bool parseType(std::string_view s, Type* t) {
    for (int i = 0; i < 8; ++i)
        if (s == kTypes[i].name || s == kTypes[i].alias) {
            *t = Type(i);
            return true;
        }
    return false;
}

// What a property's values are read into.
enum class Role : uint8_t { Skip, X, Y, Z, NX, NY, NZ, U, V, VertexIndices, FaceIndex };

struct Property {
    std::string name;
    bool isList = false;
    Type countType = Type::UInt8, type = Type::Float32;
    Role role = Role::Skip;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    int line = 0;  // of its header line
    std::vector<Property> props;
};

std::vector<std::string_view> splitWords(std::string_view line) {
    std::vector<std::string_view> words;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

// A header line or token for a message: at most 40 characters, non-printable bytes as '?'.
std::string quoted(std::string_view s) {
    std::string out = "\"";
    for (size_t i = 0; i < s.size() && i < 40; ++i) out += (s[i] >= 32 && s[i] < 127) ? s[i] : '?';
    return out + (s.size() > 40 ? "...\"" : "\"");
}

// A number for a message: "nan", "1e+300", "12".
std::string num(double v, const char* format = "%.9g") {
    char buf[400];
    std::snprintf(buf, sizeof(buf), format, v);
    return buf;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

class PlyParser {
  public:
    PlyParser(std::string_view bytes, const std::string& name, const FileLoc& loc)
        : data_(bytes), name_(name), loc_(loc) {}

    PlyMesh parse() {
        parseHeader();
        assignRoles();
        checkSizes();
        PlyMesh mesh;
        mesh.P.reserve(size_t(vertex_->count));
        if (hasNormals_) mesh.N.reserve(size_t(vertex_->count));
        if (hasUV_) mesh.uv.reserve(size_t(vertex_->count));
        mesh.triIndices.reserve(3 * size_t(face_->count));
        for (const Element& e : elements_) {
            if (e.props.empty()) continue;  // nothing to read, however many there are
            for (uint64_t i = 0; i < e.count; ++i) {
                if (&e == vertex_)
                    readVertex(e, i, &mesh);
                else if (&e == face_)
                    readFace(e, i, &mesh);
                else
                    for (const Property& p : e.props) skipProperty(p, e, i);
            }
        }
        warnAboutTrailingData();
        return mesh;
    }

  private:
    [[noreturn]] void fail(const std::string& msg) const { errorAt(loc_, "plymesh \"" + name_ + "\": " + msg); }

    // "vertex 12 of 100, at line 30" in ASCII, "..., at byte 1234" in binary: where the reader is now.
    std::string where(const Element& e, uint64_t i) const {
        std::string at =
            format_ == Format::Ascii ? "line " + std::to_string(line_) : "byte " + std::to_string(pos_);
        return e.name + " " + std::to_string(i) + " of " + std::to_string(e.count) + ", at " + at;
    }

    void parseHeader() {
        bool haveFormat = false, ended = false;
        int lineNo = 0;
        while (!ended) {
            ++lineNo;
            size_t eol = data_.find('\n', pos_);
            if (eol == std::string_view::npos) {
                if (lineNo == 1 && data_.substr(0, 3) != "ply")
                    fail("not a PLY file (it does not start with \"ply\")");
                fail("truncated header: the file ends at header line " + std::to_string(lineNo) +
                     " before \"end_header\"");
            }
            std::string_view line = data_.substr(pos_, eol - pos_);
            pos_ = eol + 1;
            std::vector<std::string_view> w = splitWords(line);
            std::string at = " (header line " + std::to_string(lineNo) + ")";
            if (lineNo == 1) {
                if (w.size() != 1 || w[0] != "ply") fail("not a PLY file (it does not start with \"ply\")");
            } else if (w.empty() || w[0] == "comment" || w[0] == "obj_info") {
                // nothing to read
            } else if (w[0] == "format") {
                if (haveFormat || !elements_.empty()) fail("misplaced or second \"format\" line" + at);
                if (w.size() != 3) fail("bad format line " + quoted(line) + at);
                if (w[1] == "ascii")
                    format_ = Format::Ascii;
                else if (w[1] == "binary_little_endian")
                    format_ = Format::BinaryLE;
                else if (w[1] == "binary_big_endian")
                    format_ = Format::BinaryBE;
                else
                    fail("unknown format " + quoted(w[1]) + at);
                if (w[2] != "1.0") fail("unsupported PLY version " + quoted(w[2]) + " (1.0 is)" + at);
                haveFormat = true;
            } else if (w[0] == "element") {
                if (!haveFormat) fail("\"element\" before the \"format\" line" + at);
                Element e;
                bool ok = w.size() == 3;
                if (ok) {
                    auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
                    ok = r.ec == std::errc() && r.ptr == w[2].data() + w[2].size();
                }
                if (!ok) fail("bad element line " + quoted(line) + " (expected: element <name> <count>)" + at);
                e.name = std::string(w[1]);
                e.line = lineNo;
                elements_.push_back(std::move(e));
            } else if (w[0] == "property") {
                parseProperty(w, line, at);
            } else if (w[0] == "end_header" && w.size() == 1) {
                ended = true;
            } else {
                fail("unexpected header line " + quoted(line) + at);
            }
        }
        if (!haveFormat) fail("the header has no \"format\" line");
        line_ = lineNo + 1;  // where the ASCII data starts
    }

    void parseProperty(const std::vector<std::string_view>& w, std::string_view line, const std::string& at) {
        if (elements_.empty()) fail("\"property\" before any \"element\"" + at);
        Property p;
        bool ok;
        if (w.size() >= 2 && w[1] == "list") {
            ok = w.size() == 5;
            if (ok && !parseType(w[2], &p.countType)) fail("unknown list count type " + quoted(w[2]) + at);
            if (ok && !parseType(w[3], &p.type)) fail("unknown property type " + quoted(w[3]) + at);
            if (ok && info(p.countType).isFloat)
                fail("the count type of list " + quoted(w[4]) + " is " + quoted(w[2]) +
                     "; it must be an integer type" + at);
            p.isList = true;
        } else {
            ok = w.size() == 3;
            if (ok && !parseType(w[1], &p.type)) fail("unknown property type " + quoted(w[1]) + at);
        }
        if (!ok) fail("bad property line " + quoted(line) + at);
        p.name = std::string(w.back());
        Element& e = elements_.back();
        for (const Property& q : e.props)
            if (q.name == p.name) fail("element \"" + e.name + "\" has two properties " + quoted(p.name) + at);
        e.props.push_back(std::move(p));
    }

    Property* find(Element& e, const char* name) {
        for (Property& p : e.props)
            if (p.name == name) return &p;
        return nullptr;
    }

    // Which element is the mesh's vertices and faces, and which properties are read into what.
    void assignRoles() {
        for (Element& e : elements_) {
            Element** slot = e.name == "vertex" ? &vertex_ : e.name == "face" ? &face_ : nullptr;
            if (!slot) continue;
            if (*slot) fail("two \"" + e.name + "\" elements (header line " + std::to_string(e.line) + ")");
            *slot = &e;
        }
        if (!vertex_ || !face_) fail(std::string("no \"") + (vertex_ ? "face" : "vertex") + "\" element");
        if (vertex_->count == 0 || face_->count == 0)
            fail(std::string("the header declares no ") + (vertex_->count == 0 ? "vertices" : "faces"));
        if (vertex_->count > uint64_t(INT32_MAX))
            fail("more vertices (" + std::to_string(vertex_->count) + ") than 32-bit indices can address");
        const Role xyz[] = {Role::X, Role::Y, Role::Z};
        const char* names[] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k) {
            Property* p = find(*vertex_, names[k]);
            if (!p || p->isList)
                fail(std::string("the vertex element has no scalar property \"") + names[k] + "\"");
            p->role = xyz[k];
        }
        hasNormals_ = assignScalars({"nx", "ny", "nz"}, {Role::NX, Role::NY, Role::NZ});
        static const char* uvNames[4][2] = {
            {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
        for (auto& uv : uvNames)
            if (!hasUV_) hasUV_ = assignScalars({uv[0], uv[1]}, {Role::U, Role::V});
        Property* vi = find(*face_, "vertex_indices");
        if (!vi || !vi->isList) vi = find(*face_, "vertex_index");
        if (!vi || !vi->isList) fail("the face element has no list property \"vertex_indices\"");
        vi->role = Role::VertexIndices;
        if (Property* fi = find(*face_, "face_indices"); fi && !fi->isList) fi->role = Role::FaceIndex;
    }

    // Gives the vertex properties `names` their roles if all of them are there as scalars.
    bool assignScalars(std::initializer_list<const char*> names, std::initializer_list<Role> roles) {
        for (const char* n : names)
            if (Property* p = find(*vertex_, n); !p || p->isList) return false;
        auto r = roles.begin();
        for (const char* n : names) find(*vertex_, n)->role = *r++;
        return true;
    }

    // Refuses counts whose data cannot fit in what follows the header, before anything is allocated: a binary
    // element takes at least its scalars' and list counts' bytes, an ASCII one a character per value.
    void checkSizes() const {
        double needed = 0;
        for (const Element& e : elements_) {
            double least = 0;
            for (const Property& p : e.props) {
                const bool ascii = format_ == Format::Ascii;
                least += ascii ? 1 : info(p.isList ? p.countType : p.type).size;  // lists may be empty
            }
            needed += double(e.count) * least;
        }
        const size_t have = data_.size() - pos_;
        if (needed > double(have))
            fail("the header declares " + std::to_string(vertex_->count) + " vertices and " +
                 std::to_string(face_->count) + " faces, whose data take at least " + num(needed, "%.0f") +
                 " bytes, but only " + std::to_string(have) +
                 " bytes follow the header (the file is truncated or its counts are wrong)");
    }

    double value(Type t, const Element& e, uint64_t i) {
        return format_ == Format::Ascii ? ascii(t, e, i) : binary(t, e, i);
    }

    double binary(Type t, const Element& e, uint64_t i) {
        const int size = info(t).size;
        if (data_.size() - pos_ < size_t(size)) fail("truncated data: the file ends in " + where(e, i));
        unsigned char b[8];
        std::memcpy(b, data_.data() + pos_, size_t(size));
        pos_ += size_t(size);
        constexpr bool kHostLittle = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
        if ((format_ == Format::BinaryLE) != kHostLittle) std::reverse(b, b + size);
        switch (t) {
            case Type::Int8:
                return double(int8_t(b[0]));
            case Type::UInt8:
                return double(b[0]);
            case Type::Int16:
                return load<int16_t>(b);
            case Type::UInt16:
                return load<uint16_t>(b);
            case Type::Int32:
                return load<int32_t>(b);
            case Type::UInt32:
                return load<uint32_t>(b);
            case Type::Float32:
                return load<float>(b);
            case Type::Float64:
                return load<double>(b);
        }
        return 0;
    }

    template <typename T>
    static double load(const unsigned char* b) {
        T v;
        std::memcpy(&v, b, sizeof(T));
        return double(v);
    }

    double ascii(Type t, const Element& e, uint64_t i) {
        while (pos_ < data_.size() && isSpace(data_[pos_])) line_ += data_[pos_++] == '\n';
        if (pos_ == data_.size()) fail("truncated data: the file ends in " + where(e, i));
        size_t start = pos_;
        while (pos_ < data_.size() && !isSpace(data_[pos_])) ++pos_;
        std::string_view tok = data_.substr(start, pos_ - start);
        const char *b = tok.data(), *end = b + tok.size();
        if (tok.size() > 1 && b[0] == '+' && b[1] != '-' && b[1] != '+') ++b;  // from_chars takes no '+'
        double v = 0;
        bool ok;
        if (info(t).isFloat) {
            auto r = std::from_chars(b, end, v);
            ok = r.ec == std::errc() && r.ptr == end;
        } else {
            long long n = 0;
            auto r = std::from_chars(b, end, n);
            ok = r.ec == std::errc() && r.ptr == end && double(n) >= info(t).lo && double(n) <= info(t).hi;
            v = double(n);
        }
        if (!ok) fail("bad number " + quoted(tok) + " for a " + info(t).name + " value in " + where(e, i));
        return v;
    }

    void skipProperty(const Property& p, const Element& e, uint64_t i) {
        if (!p.isList) {
            value(p.type, e, i);
            return;
        }
        const uint64_t n = listCount(p, e, i);
        const size_t left = data_.size() - pos_;
        if (format_ != Format::Ascii) {
            if (n > left / size_t(info(p.type).size)) fail("truncated data: the file ends in " + where(e, i));
            pos_ += size_t(n) * size_t(info(p.type).size);
            return;
        }
        if (n > left) fail("truncated data: the file ends in " + where(e, i));  // a character per value at least
        for (uint64_t k = 0; k < n; ++k) value(p.type, e, i);
    }

    uint64_t listCount(const Property& p, const Element& e, uint64_t i) {
        double n = value(p.countType, e, i);
        if (n < 0) fail("negative list length " + num(n) + " of " + quoted(p.name) + " in " + where(e, i));
        return uint64_t(n);
    }

    void readVertex(const Element& e, uint64_t i, PlyMesh* mesh) {
        float v[int(Role::V) + 1] = {};
        for (const Property& p : e.props) {
            if (p.role == Role::Skip) {
                skipProperty(p, e, i);
                continue;
            }
            double d = value(p.type, e, i);
            if (!(std::abs(d) <= double(FLT_MAX)))
                fail("vertex " + std::to_string(i) + ": " + quoted(p.name) + " is " + num(d) +
                     "; positions, normals and uv must be finite floats (" + where(e, i) + ")");
            v[int(p.role)] = float(d);
        }
        mesh->P.emplace_back(v[int(Role::X)], v[int(Role::Y)], v[int(Role::Z)]);
        if (hasNormals_) mesh->N.emplace_back(v[int(Role::NX)], v[int(Role::NY)], v[int(Role::NZ)]);
        if (hasUV_) mesh->uv.emplace_back(v[int(Role::U)], v[int(Role::V)]);
    }

    void readFace(const Element& e, uint64_t i, PlyMesh* mesh) {
        for (const Property& p : e.props) {
            if (p.role == Role::FaceIndex) {
                double d = value(p.type, e, i);
                if (!(d >= -2147483648.0 && d <= 2147483647.0) || d != std::floor(d))
                    fail("face_indices value " + num(d) + " is not a 32-bit integer in " + where(e, i));
                mesh->faceIndices.push_back(int(d));
                continue;
            }
            if (p.role != Role::VertexIndices) {
                skipProperty(p, e, i);
                continue;
            }
            const uint64_t n = listCount(p, e, i);
            if (n < 3 || n > 4)
                fail("face " + std::to_string(i) + " has " + std::to_string(n) +
                     " vertices; only triangles and quads are supported (" + where(e, i) + ")");
            int idx[4];
            for (uint64_t k = 0; k < n; ++k) {
                double d = value(p.type, e, i);
                if (!(d >= 0 && d < double(vertex_->count)) || d != std::floor(d))
                    fail("vertex index " + num(d) + " of face " + std::to_string(i) + " out of range [0, " +
                         std::to_string(vertex_->count) + ") (" + where(e, i) + ")");
                idx[k] = int(d);
            }
            std::vector<int>& out = n == 3 ? mesh->triIndices : mesh->quadIndices;
            out.insert(out.end(), idx, idx + n);
        }
    }

    void warnAboutTrailingData() {
        if (format_ == Format::Ascii)
            while (pos_ < data_.size() && isSpace(data_[pos_])) line_ += data_[pos_++] == '\n';
        if (pos_ == data_.size()) return;
        std::string at =
            format_ == Format::Ascii ? "line " + std::to_string(line_) : "byte " + std::to_string(pos_);
        warn(loc_, "plymesh \"" + name_ + "\": ignored " + std::to_string(data_.size() - pos_) +
                       " bytes after the declared elements (from " + at + ")");
    }

    std::string_view data_;
    std::string name_;
    FileLoc loc_;
    size_t pos_ = 0;
    int line_ = 0;  // ASCII data: the line of pos_
    Format format_ = Format::Ascii;
    std::vector<Element> elements_;
    Element *vertex_ = nullptr, *face_ = nullptr;
    bool hasNormals_ = false, hasUV_ = false;
};

}  // namespace

PlyMesh parsePly(std::string_view bytes, const std::string& name, const FileLoc& loc) {
    return PlyParser(bytes, name, loc).parse();
}

}  // namespace lc
