// Tracked parameter lookups (pbrt-v4's ParameterDictionary semantics: every lookup marks the parameter used).
#include "host/parser/params.h"

#include <charconv>
#include <cmath>

#include "host/parser/spectra.h"

namespace lc {

std::string normalizeParameterType(const std::string& type) {
    if (type == "point") return "point3";
    if (type == "vector") return "vector3";
    if (type == "normal3") return "normal";
    if (type == "color") return "rgb";
    return type;
}

namespace {

size_t valueCount(const ParsedParameter& p) {
    return p.floats.size() + p.ints.size() + p.strings.size() + p.bools.size();
}

[[noreturn]] void wrongType(const ParsedParameter& p, const std::string& expected) {
    errorAt(p.loc,
            "parameter '" + p.name + "' is a '" + normalizeParameterType(p.type) + "', expected " + expected);
}

void checkCount(const ParsedParameter& p, size_t expected) {
    size_t n = valueCount(p);
    if (n != expected)
        errorAt(p.loc, "parameter '" + p.name + "' has " + std::to_string(n) + " value" + (n == 1 ? "" : "s") +
                           ", expected " + std::to_string(expected));
}

void checkMultiple(const ParsedParameter& p, size_t k) {
    size_t n = valueCount(p);
    if (n % k != 0)
        errorAt(p.loc, "parameter '" + p.name + "' has " + std::to_string(n) + " values, not a multiple of " +
                           std::to_string(k));
}

std::string fmt(float v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof(buf), v);
    return std::string(buf, r.ptr);
}

std::string quoteString(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
        switch (c) {
            case '"':
                q += "\\\"";
                break;
            case '\\':
                q += "\\\\";
                break;
            case '\n':
                q += "\\n";
                break;
            case '\t':
                q += "\\t";
                break;
            default:
                q += c;
        }
    }
    return q + "\"";
}

// rgb values as given: finite, >= 0, and <= 1 for reflectances.
RGB checkedRGB(const ParsedParameter& p, size_t i, SpectrumType type) {
    RGB c(p.floats[i], p.floats[i + 1], p.floats[i + 2]);
    if (!c.isFinite() || c.minComponent() < 0)
        errorAt(p.loc, "negative or non-finite rgb value (" + fmt(c.r) + ", " + fmt(c.g) + ", " + fmt(c.b) +
                           ") for '" + p.name + "'");
    if (type == SpectrumType::Albedo && c.maxComponent() > 1)
        errorAt(p.loc, "rgb reflectance (" + fmt(c.r) + ", " + fmt(c.g) + ", " + fmt(c.b) + ") for '" + p.name +
                           "' must be <= 1");
    return c;
}

RGB blackbodyRGB(const ParsedParameter& p, float kelvin, float scale, SpectrumType type) {
    if (!(kelvin > 0) || !std::isfinite(kelvin))
        errorAt(p.loc, "blackbody temperature " + fmt(kelvin) + " for '" + p.name + "' must be positive");
    // The pbrt-v3 [temperature scale] form: a negative scale would give a negative color (found by fuzzing).
    if (!(scale >= 0) || !std::isfinite(scale))
        errorAt(p.loc, "blackbody scale " + fmt(scale) + " for '" + p.name + "' must be >= 0");
    if (type == SpectrumType::Illuminant) return blackbodyToRGBUnitLuminance(kelvin) * scale;
    RGB c = blackbodyToRGB(kelvin) * scale;
    return type == SpectrumType::Albedo ? rgbClamp(c, 0.f, 1.f) : c;
}

}  // namespace

ParameterDictionary::ParameterDictionary(ParsedParameterVector params, FileLoc directiveLoc)
    : params_(std::move(params)), directiveLoc_(std::move(directiveLoc)) {}

void ParameterDictionary::addDefaults(const ParsedParameterVector& defaults) {
    for (const ParsedParameter& d : defaults) {
        if (find(d.name)) continue;
        params_.push_back(d);
        params_.back().isDefault = true;
        params_.back().used = false;
    }
}

const ParsedParameter* ParameterDictionary::find(const std::string& name) const {
    for (const ParsedParameter& p : params_)
        if (p.name == name) return &p;
    return nullptr;
}

float ParameterDictionary::getOneFloat(const std::string& name, float def) const {
    const ParsedParameter* p = find(name);
    if (!p) return def;
    std::string t = normalizeParameterType(p->type);
    if (t != "float" && t != "integer") wrongType(*p, "'float'");
    checkCount(*p, 1);
    p->used = true;
    return t == "float" ? p->floats[0] : float(p->ints[0]);
}

int ParameterDictionary::getOneInt(const std::string& name, int def) const {
    const ParsedParameter* p = find(name);
    if (!p) return def;
    if (normalizeParameterType(p->type) != "integer") wrongType(*p, "'integer'");
    checkCount(*p, 1);
    p->used = true;
    return p->ints[0];
}

bool ParameterDictionary::getOneBool(const std::string& name, bool def) const {
    const ParsedParameter* p = find(name);
    if (!p) return def;
    if (p->type != "bool") wrongType(*p, "'bool'");
    checkCount(*p, 1);
    p->used = true;
    return p->bools[0] != 0;
}

std::string ParameterDictionary::getOneString(const std::string& name, const std::string& def) const {
    const ParsedParameter* p = find(name);
    if (!p) return def;
    if (p->type != "string") wrongType(*p, "'string'");
    checkCount(*p, 1);
    p->used = true;
    return p->strings[0];
}

namespace {
// Looks up a float-tuple parameter of one type with `n` components, marking it used; nullptr when absent.
const ParsedParameter* tuple(const ParsedParameter* p, const char* type, size_t n) {
    if (!p) return nullptr;
    if (normalizeParameterType(p->type) != type) wrongType(*p, std::string("'") + type + "'");
    checkCount(*p, n);
    p->used = true;
    return p;
}
}  // namespace

Point2 ParameterDictionary::getOnePoint2(const std::string& name, Point2 def) const {
    const ParsedParameter* p = tuple(find(name), "point2", 2);
    return p ? Point2(p->floats[0], p->floats[1]) : def;
}
Vec2 ParameterDictionary::getOneVector2(const std::string& name, Vec2 def) const {
    const ParsedParameter* p = tuple(find(name), "vector2", 2);
    return p ? Vec2(p->floats[0], p->floats[1]) : def;
}
Point3 ParameterDictionary::getOnePoint3(const std::string& name, Point3 def) const {
    const ParsedParameter* p = tuple(find(name), "point3", 3);
    return p ? Point3(p->floats[0], p->floats[1], p->floats[2]) : def;
}
Vec3 ParameterDictionary::getOneVector3(const std::string& name, Vec3 def) const {
    const ParsedParameter* p = tuple(find(name), "vector3", 3);
    return p ? Vec3(p->floats[0], p->floats[1], p->floats[2]) : def;
}
Normal3 ParameterDictionary::getOneNormal(const std::string& name, Normal3 def) const {
    const ParsedParameter* p = tuple(find(name), "normal", 3);
    return p ? Normal3(p->floats[0], p->floats[1], p->floats[2]) : def;
}

std::optional<RGB> ParameterDictionary::getOneRGB(const std::string& name, SpectrumType type) const {
    const ParsedParameter* p = find(name);
    if (!p) return std::nullopt;
    std::string t = normalizeParameterType(p->type);
    RGB result;
    if (t == "rgb") {
        checkCount(*p, 3);
        result = checkedRGB(*p, 0, type);
    } else if (t == "blackbody") {
        // pbrt-v4 takes one temperature; pbrt-v3 files give [temperature scale].
        if (p->floats.size() == 2) {
            warnOnce(p->loc,
                     "blackbody with [temperature scale] is pbrt-v3 syntax; pbrt-v4 takes one temperature");
            result = blackbodyRGB(*p, p->floats[0], p->floats[1], type);
        } else {
            checkCount(*p, 1);
            result = blackbodyRGB(*p, p->floats[0], 1.f, type);
        }
    } else if (t == "spectrum") {
        if (!p->strings.empty()) {
            checkCount(*p, 1);
            std::optional<RGB> named = namedSpectrumToRGB(p->strings[0], type);
            if (!named) errorAt(p->loc, "unknown named spectrum '" + p->strings[0] + "'");
            result = *named;
        } else {
            if (p->floats.size() < 2 || p->floats.size() % 2 != 0)
                errorAt(p->loc, "spectrum '" + p->name + "' needs wavelength/value pairs, got " +
                                    std::to_string(p->floats.size()) + " values");
            for (size_t i = 1; i < p->floats.size(); i += 2) {
                float v = p->floats[i];
                if (!std::isfinite(v) || v < 0)
                    errorAt(p->loc, "negative or non-finite spectrum value " + fmt(v) + " for '" + p->name + "'");
                if (type == SpectrumType::Albedo && v > 1)
                    errorAt(p->loc, "spectrum reflectance value " + fmt(v) + " at " + fmt(p->floats[i - 1]) +
                                        " nm for '" + p->name + "' must be <= 1");
            }
            result = sampledSpectrumToRGB(p->floats, type);
        }
    } else {
        wrongType(*p, "'rgb', 'spectrum' or 'blackbody'");
    }
    // Finite inputs can still overflow: integrating values near FLT_MAX gives inf (found by fuzzing).
    if (!result.isFinite())
        errorAt(p->loc, "the color of '" + p->name + "' overflows (values too large)");
    p->used = true;
    return result;
}

RGB ParameterDictionary::getOneRGB(const std::string& name, RGB def, SpectrumType type) const {
    return getOneRGB(name, type).value_or(def);
}

std::string ParameterDictionary::getTexture(const std::string& name) const {
    const ParsedParameter* p = find(name);
    // A parameter of another type (say "rgb Kd") is left for the caller's RGB/float lookup.
    if (!p || p->type != "texture") return "";
    checkCount(*p, 1);
    p->used = true;
    return p->strings[0];
}

std::vector<float> ParameterDictionary::getFloatArray(const std::string& name) const {
    const ParsedParameter* p = find(name);
    if (!p) return {};
    std::string t = normalizeParameterType(p->type);
    if (t != "float" && t != "integer") wrongType(*p, "'float'");
    p->used = true;
    if (t == "float") return p->floats;
    return std::vector<float>(p->ints.begin(), p->ints.end());
}

std::vector<int> ParameterDictionary::getIntArray(const std::string& name) const {
    const ParsedParameter* p = find(name);
    if (!p) return {};
    if (p->type != "integer") wrongType(*p, "'integer'");
    p->used = true;
    return p->ints;
}

std::vector<uint8_t> ParameterDictionary::getBoolArray(const std::string& name) const {
    const ParsedParameter* p = find(name);
    if (!p) return {};
    if (p->type != "bool") wrongType(*p, "'bool'");
    p->used = true;
    return p->bools;
}

std::vector<std::string> ParameterDictionary::getStringArray(const std::string& name) const {
    const ParsedParameter* p = find(name);
    if (!p) return {};
    if (p->type != "string") wrongType(*p, "'string'");
    p->used = true;
    return p->strings;
}

namespace {
template <typename T, size_t N>
std::vector<T> tupleArray(const ParsedParameter* p, const char* type) {
    std::vector<T> out;
    if (!p) return out;
    if (normalizeParameterType(p->type) != type) wrongType(*p, std::string("'") + type + "'");
    checkMultiple(*p, N);
    p->used = true;
    out.reserve(p->floats.size() / N);
    for (size_t i = 0; i + N <= p->floats.size(); i += N) {
        if constexpr (N == 2)
            out.emplace_back(p->floats[i], p->floats[i + 1]);
        else
            out.emplace_back(p->floats[i], p->floats[i + 1], p->floats[i + 2]);
    }
    return out;
}
}  // namespace

std::vector<Point2> ParameterDictionary::getPoint2Array(const std::string& name) const {
    return tupleArray<Point2, 2>(find(name), "point2");
}
std::vector<Vec2> ParameterDictionary::getVector2Array(const std::string& name) const {
    return tupleArray<Vec2, 2>(find(name), "vector2");
}
std::vector<Point3> ParameterDictionary::getPoint3Array(const std::string& name) const {
    return tupleArray<Point3, 3>(find(name), "point3");
}
std::vector<Vec3> ParameterDictionary::getVector3Array(const std::string& name) const {
    return tupleArray<Vec3, 3>(find(name), "vector3");
}
std::vector<Normal3> ParameterDictionary::getNormalArray(const std::string& name) const {
    return tupleArray<Normal3, 3>(find(name), "normal");
}

std::vector<RGB> ParameterDictionary::getRGBArray(const std::string& name, SpectrumType type) const {
    const ParsedParameter* p = find(name);
    if (!p) return {};
    std::string t = normalizeParameterType(p->type);
    std::vector<RGB> out;
    if (t == "rgb") {
        checkMultiple(*p, 3);
        for (size_t i = 0; i + 3 <= p->floats.size(); i += 3) out.push_back(checkedRGB(*p, i, type));
    } else if (t == "blackbody") {
        for (float k : p->floats) out.push_back(blackbodyRGB(*p, k, 1.f, type));
    } else if (t == "spectrum") {
        out.push_back(*getOneRGB(name, type));  // one spectrum: one color
    } else {
        wrongType(*p, "'rgb', 'spectrum' or 'blackbody'");
    }
    p->used = true;
    return out;
}

std::string ParameterDictionary::typeOf(const std::string& name) const {
    const ParsedParameter* p = find(name);
    return p ? normalizeParameterType(p->type) : std::string();
}

FileLoc ParameterDictionary::locationOf(const std::string& name) const {
    const ParsedParameter* p = find(name);
    return p ? p->loc : directiveLoc_;
}

void ParameterDictionary::checkUnused() const {
    for (const ParsedParameter& p : params_)
        if (!p.used && !p.isDefault) errorAt(p.loc, "unused parameter \"" + p.type + " " + p.name + "\"");
}

void ParameterDictionary::markUsed(const std::string& name) const {
    for (const ParsedParameter& p : params_)
        if (p.name == name) p.used = true;
}

std::string ParameterDictionary::toString() const {
    std::string s;
    for (const ParsedParameter& p : params_) {
        if (!s.empty()) s += ' ';
        s += quoteString(p.type + " " + p.name) + " [";  // a name may hold '"' or '\\' (escaped in the file)
        for (float v : p.floats) s += " " + fmt(v);
        for (int v : p.ints) s += " " + std::to_string(v);
        for (const std::string& v : p.strings) s += " " + quoteString(v);
        for (uint8_t v : p.bools) s += v ? " true" : " false";
        s += " ]";
    }
    return s;
}

}  // namespace lc
