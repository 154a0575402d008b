// The parser fuzz harness: every directive's parameters go through every lookup of ParameterDictionary, and
// what the dictionary returns is checked against what params.h promises.
#include "fuzz/parse_harness.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

#include "fuzz/null_target.h"
#include "host/parser/spectra.h"
#include "host/parser/tokenizer.h"

namespace lc {

namespace {

bool refuseEveryFile(const std::string&, std::string*) { return false; }

[[noreturn]] void broken(const FileLoc& loc, const std::string& what) {
    throw HarnessInvariantError("fuzz harness invariant broken at " + loc.toString() + ": " + what);
}

bool sameLoc(const FileLoc& a, const FileLoc& b) {
    return a.file == b.file && a.line == b.line && a.column == b.column;
}

bool sameBits(float a, float b) {
    uint32_t x, y;
    std::memcpy(&x, &a, 4);
    std::memcpy(&y, &b, 4);
    return x == y;
}

// Runs one lookup; a SceneError is an accepted answer (wrong type, wrong count, bad value).
template <typename F>
void tryLookup(F f) {
    try {
        f();
    } catch (const SceneError&) {
    }
}

constexpr SpectrumType kSpectrumTypes[] = {SpectrumType::Albedo, SpectrumType::Unbounded,
                                           SpectrumType::Illuminant};

// params.h: colors are finite and >= 0; reflectances (Albedo) are also <= 1.
void checkColor(const RGB& c, SpectrumType type, const ParsedParameter& p) {
    if (!c.isFinite() || c.minComponent() < 0)
        broken(p.loc, "color lookup of '" + p.name + "' returned a negative or non-finite value");
    if (type == SpectrumType::Albedo && c.maxComponent() > 1)
        broken(p.loc, "albedo lookup of '" + p.name + "' returned a value above 1");
}

template <typename T>
void checkTupleCount(const std::vector<T>& v, size_t n, const ParsedParameter& p) {
    if (v.size() * n != p.floats.size()) broken(p.loc, "tuple array of '" + p.name + "' lost values");
}

// Looks `p` (the first parameter of its name, which is what the dictionary finds) up in every way.
void lookUpEveryWay(const ParameterDictionary& d, const ParsedParameter& p) {
    const std::string& n = p.name;
    if (d.typeOf(n) != normalizeParameterType(p.type)) broken(p.loc, "typeOf('" + n + "') disagrees");
    if (!d.has(n)) broken(p.loc, "has('" + n + "') is false for a given parameter");
    if (!sameLoc(d.locationOf(n), p.loc)) broken(p.loc, "locationOf('" + n + "') is not where it stands");

    tryLookup([&] { d.getOneFloat(n, 0.f); });
    tryLookup([&] { d.getOneInt(n, 0); });
    tryLookup([&] { d.getOneBool(n, false); });
    tryLookup([&] { d.getOneString(n, ""); });
    tryLookup([&] { d.getOnePoint2(n, {}); });
    tryLookup([&] { d.getOneVector2(n, {}); });
    tryLookup([&] { d.getOnePoint3(n, {}); });
    tryLookup([&] { d.getOneVector3(n, {}); });
    tryLookup([&] { d.getOneNormal(n, {}); });
    tryLookup([&] { d.getTexture(n); });
    for (SpectrumType type : kSpectrumTypes) {
        tryLookup([&] {
            std::optional<RGB> c = d.getOneRGB(n, type);
            if (!c) broken(p.loc, "getOneRGB('" + n + "') found nothing for a given parameter");
            checkColor(*c, type, p);
        });
        tryLookup([&] { checkColor(d.getOneRGB(n, RGB(0.5f), type), type, p); });
        tryLookup([&] {
            for (const RGB& c : d.getRGBArray(n, type)) checkColor(c, type, p);
        });
    }
    tryLookup([&] {
        std::vector<float> v = d.getFloatArray(n);
        if (v.size() != p.floats.size() + p.ints.size()) broken(p.loc, "float array of '" + n + "' lost values");
    });
    tryLookup([&] { d.getIntArray(n); });
    tryLookup([&] { d.getBoolArray(n); });
    tryLookup([&] { d.getStringArray(n); });
    tryLookup([&] { checkTupleCount(d.getPoint2Array(n), 2, p); });
    tryLookup([&] { checkTupleCount(d.getVector2Array(n), 2, p); });
    tryLookup([&] { checkTupleCount(d.getPoint3Array(n), 3, p); });
    tryLookup([&] { checkTupleCount(d.getVector3Array(n), 3, p); });
    tryLookup([&] { checkTupleCount(d.getNormalArray(n), 3, p); });
}

// An absent name gives the default (or nothing) from every lookup.
void lookUpAbsent(const ParameterDictionary& d) {
    const std::string n = "\x01 absent";  // cannot be a parameter name: names contain no spaces
    if (d.has(n) || !sameLoc(d.locationOf(n), d.directiveLocation()))
        broken(d.directiveLocation(), "an absent parameter is reported present");
    if (d.getOneFloat(n, 2.5f) != 2.5f || d.getOneInt(n, 7) != 7 || d.getOneString(n, "x") != "x" ||
        !d.getOneBool(n, true) || d.getOneRGB(n, SpectrumType::Albedo) || !d.getTexture(n).empty() ||
        !d.getFloatArray(n).empty() || !d.getPoint3Array(n).empty() ||
        !d.getRGBArray(n, SpectrumType::Unbounded).empty())
        broken(d.directiveLocation(), "an absent parameter did not give the default");
}

// Records the parameters of the one Shape directive that the round trip parses.
class RecordingTarget : public NullParserTarget {
  public:
    ParsedParameterVector params;
    void shape(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        directive(loc);
        params = std::move(ps);
    }
};

// toString() is "all parameters in pbrt syntax": parsing it again must give back the same parameters.
// Values without a pbrt spelling are left out: NaN (to_chars writes "nan", which the tokenizer reads as a word).
void checkRoundTrip(const ParameterDictionary& d) {
    for (const ParsedParameter& p : d.parameters())
        for (float f : p.floats)
            if (std::isnan(f)) return;
    std::string text = "Shape \"roundtrip\" " + d.toString();
    RecordingTarget rec;
    try {
        parseString(&rec, text, "<roundtrip>");
    } catch (const SceneError& e) {
        broken(d.directiveLocation(), std::string("toString() does not parse back: ") + e.what());
    }
    const ParsedParameterVector& a = d.parameters();
    const ParsedParameterVector& b = rec.params;
    if (a.size() != b.size()) broken(d.directiveLocation(), "toString() round trip changed the parameter count");
    for (size_t i = 0; i < a.size(); ++i) {
        bool same = a[i].type == b[i].type && a[i].name == b[i].name && a[i].ints == b[i].ints &&
                    a[i].strings == b[i].strings && a[i].bools == b[i].bools &&
                    a[i].floats.size() == b[i].floats.size();
        for (size_t k = 0; same && k < a[i].floats.size(); ++k) same = sameBits(a[i].floats[k], b[i].floats[k]);
        if (!same) broken(a[i].loc, "toString() round trip changed parameter '" + a[i].name + "'");
    }
}

bool throwsSceneError(const ParameterDictionary& d) {
    try {
        d.checkUnused();
    } catch (const SceneError&) {
        return true;
    }
    return false;
}

// True when some parameter given in the directive itself (not an Attribute default) is not marked used.
bool hasUnused(const ParameterDictionary& d) {
    for (const ParsedParameter& p : d.parameters())
        if (!p.used && !p.isDefault) return true;
    return false;
}

void exerciseDictionary(ParsedParameterVector params, const FileLoc& loc, const ParsedParameterVector* defaults) {
    ParameterDictionary d(std::move(params), loc);
    if (defaults) d.addDefaults(*defaults);
    checkRoundTrip(d);
    // Before any lookup every parameter of the directive is unused.
    if (throwsSceneError(d) != hasUnused(d)) broken(loc, "checkUnused() before any lookup is wrong");

    std::map<std::string, bool> done;
    for (const ParsedParameter& p : d.parameters())
        if (!done[p.name]) {
            done[p.name] = true;
            lookUpEveryWay(d, p);
        }
    lookUpAbsent(d);
    // The check the scene builder runs: it must throw exactly when a given parameter was never read.
    if (throwsSceneError(d) != hasUnused(d)) broken(loc, "checkUnused() disagrees with the used marks");
    for (const ParsedParameter& p : d.parameters()) d.markUsed(p.name);
    if (throwsSceneError(d)) broken(loc, "checkUnused() throws after markUsed() of every parameter");
}

// Keeps the Attribute defaults per AttributeBegin/End block, as the scene builder does.
class ExercisingTarget : public NullParserTarget {
  public:
    void colorSpace(const std::string& name, FileLoc loc) override {
        directive(loc);
        if (!setColorSpace(name)) broken(loc, "the parser passed an unknown color space '" + name + "'");
    }
    void attributeBegin(FileLoc loc) override {
        directive(loc);
        stack_.push_back(defaults_);
    }
    void attributeEnd(FileLoc loc) override {
        directive(loc);
        if (stack_.empty()) return;
        defaults_ = std::move(stack_.back());
        stack_.pop_back();
    }
    void attribute(const std::string& target, ParsedParameterVector params, FileLoc loc) override {
        directive(loc);
        for (const ParsedParameter& p : params)
            if (!p.isDefault) broken(p.loc, "an Attribute parameter arrived without isDefault");
        ParsedParameterVector& d = defaults_[target];
        for (ParsedParameter& p : params) d.push_back(std::move(p));
    }

    void camera(const std::string&, ParsedParameterVector ps, FileLoc loc) override { run(std::move(ps), loc); }
    void sampler(const std::string&, ParsedParameterVector ps, FileLoc loc) override { run(std::move(ps), loc); }
    void film(const std::string&, ParsedParameterVector ps, FileLoc loc) override { run(std::move(ps), loc); }
    void pixelFilter(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc);
    }
    void integrator(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc);
    }
    void accelerator(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc);
    }
    void makeNamedMedium(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc, "medium");
    }
    void texture(const std::string&, const std::string&, const std::string&, ParsedParameterVector ps,
                 FileLoc loc) override {
        run(std::move(ps), loc, "texture");
    }
    void material(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc, "material");
    }
    void makeNamedMaterial(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc, "material");
    }
    void lightSource(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc, "light");
    }
    void areaLightSource(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc, "light");
    }
    void shape(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        run(std::move(ps), loc, "shape");
    }

  private:
    void run(ParsedParameterVector ps, const FileLoc& loc, const char* attributeTarget = nullptr) {
        directive(loc);
        const ParsedParameterVector* defaults = nullptr;
        if (attributeTarget) {
            auto it = defaults_.find(attributeTarget);
            if (it != defaults_.end()) defaults = &it->second;
        }
        exerciseDictionary(std::move(ps), loc, defaults);
    }

    std::map<std::string, ParsedParameterVector> defaults_;
    std::vector<std::map<std::string, ParsedParameterVector>> stack_;
};

// The tokenizer alone: positions only move forward, and it ends in End or a SceneError.
void exerciseTokenizer(const std::string& text) {
    Tokenizer tok(text, "<fuzz>");
    int line = 1, column = 0;
    try {
        for (;;) {
            Token t = tok.next();
            if (t.line < line || (t.line == line && t.column <= column && t.kind != Token::End) || t.column < 1)
                broken(tok.locOf(t), "token positions went backwards");
            line = t.line;
            column = t.column;
            if (t.kind == Token::End) break;
        }
    } catch (const SceneError&) {
    }
}

}  // namespace

void installFuzzFileGuard() {
    setSceneFileHook(&refuseEveryFile);
    setWarningsQuiet(true);
}

HarnessResult exerciseParser(const std::string& text) {
    installFuzzFileGuard();
    setColorSpace("srgb");  // process-wide: an earlier input's ColorSpace must not leak into this one
    exerciseTokenizer(text);
    HarnessResult result;
    ExercisingTarget target;
    try {
        parseString(&target, text, "<fuzz>", "fuzz-base");
    } catch (const SceneError& e) {
        result.sceneError = true;
        result.message = e.what();
    }
    result.directives = target.directives();
    setColorSpace("srgb");
    return result;
}

}  // namespace lc
