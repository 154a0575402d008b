// Parsed parameters and the tracked dictionary that reads them (pbrt-v4's ParameterDictionary):
// every lookup marks a parameter used; checkUnused() reports a parameter nobody read as an error at its location.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/rgb.h"
#include "base/vecmath.h"
#include "host/core/error.h"

namespace lc {

// One "type name" [values] as written in the scene.
struct ParsedParameter {
    std::string type;  // integer float bool string rgb spectrum blackbody point2 vector2 point3 vector3 normal
                       // (alias normal3) texture; "point" / "vector" / "color" are accepted as pbrt-v3 aliases
    std::string name;
    FileLoc loc;
    std::vector<float> floats;        // numeric values (spectrum: wavelength/value pairs, .spd files already read)
    std::vector<int> ints;            // integer values
    std::vector<std::string> strings; // string, texture and named-spectrum values
    std::vector<uint8_t> bools;
    bool isDefault = false;   // came from an Attribute directive: never reported unused
    mutable bool used = false;
};
using ParsedParameterVector = std::vector<ParsedParameter>;

// A parameter type with pbrt-v3/v4 aliases normalized: "point" -> "point3", "vector" -> "vector3",
// "normal3" -> "normal", "color" -> "rgb"; other names unchanged. ParsedParameter::type keeps the spelling of
// the scene file; ParameterDictionary compares normalized types.
std::string normalizeParameterType(const std::string& type);

// How a spectrum or blackbody value turns into RGB (see host/parser/spectra.h).
enum class SpectrumType {
    Albedo,      // reflectances: must lie in [0, 1]
    Unbounded,   // eta, k, sigma_a, ...: any value >= 0
    Illuminant,  // emission: blackbody normalized to luminance 1, spectra integrated against CIE Y
};

class ParameterDictionary {
  public:
    ParameterDictionary() = default;
    // `directiveLoc` is where the directive stands (used when a parameter is absent).
    ParameterDictionary(ParsedParameterVector params, FileLoc directiveLoc);
    // Parameters from `defaults` (Attribute "shape" ...) whose names are not given here are appended.
    void addDefaults(const ParsedParameterVector& defaults);

    // Single values: absent -> default; present with another type or the wrong count -> SceneError at the
    // parameter. "float" lookups also accept an integer parameter; bool accepts true/false and "true"/"false".
    float getOneFloat(const std::string& name, float def) const;
    int getOneInt(const std::string& name, int def) const;
    bool getOneBool(const std::string& name, bool def) const;
    std::string getOneString(const std::string& name, const std::string& def) const;
    Point2 getOnePoint2(const std::string& name, Point2 def) const;
    Vec2 getOneVector2(const std::string& name, Vec2 def) const;
    Point3 getOnePoint3(const std::string& name, Point3 def) const;
    Vec3 getOneVector3(const std::string& name, Vec3 def) const;
    Normal3 getOneNormal(const std::string& name, Normal3 def) const;
    // rgb, spectrum (inline pairs, .spd file, or named such as "metal-Au-eta") or blackbody, as linear RGB in
    // the current color space; negative or non-finite components are an error at the parameter.
    std::optional<RGB> getOneRGB(const std::string& name, SpectrumType type) const;
    RGB getOneRGB(const std::string& name, RGB def, SpectrumType type) const;
    // Name of the texture a "texture" parameter refers to, or "" when absent.
    std::string getTexture(const std::string& name) const;

    // Arrays: absent -> empty. Point/vector/normal arrays need a multiple of 3 (2 for point2) values.
    std::vector<float> getFloatArray(const std::string& name) const;
    std::vector<int> getIntArray(const std::string& name) const;
    std::vector<uint8_t> getBoolArray(const std::string& name) const;
    std::vector<std::string> getStringArray(const std::string& name) const;
    std::vector<Point2> getPoint2Array(const std::string& name) const;
    std::vector<Vec2> getVector2Array(const std::string& name) const;
    std::vector<Point3> getPoint3Array(const std::string& name) const;
    std::vector<Vec3> getVector3Array(const std::string& name) const;
    std::vector<Normal3> getNormalArray(const std::string& name) const;
    std::vector<RGB> getRGBArray(const std::string& name, SpectrumType type) const;

    // The parameter's type as written ("float", "rgb", "texture", ...; aliases normalized: "point" -> "point3",
    // "vector" -> "vector3", "normal3" -> "normal", "color" -> "rgb"), or "" when absent. Does not mark it used.
    std::string typeOf(const std::string& name) const;
    bool has(const std::string& name) const { return !typeOf(name).empty(); }
    // Where the parameter stands, or the directive's location when absent.
    FileLoc locationOf(const std::string& name) const;
    const FileLoc& directiveLocation() const { return directiveLoc_; }

    // Throws SceneError at the first parameter that was given but never looked up, naming it and its type.
    void checkUnused() const;
    // Marks a parameter used without reading it (for parameters that are accepted and documented as ignored).
    void markUsed(const std::string& name) const;
    // Text of all parameters in pbrt syntax, for image metadata and ToString().
    std::string toString() const;
    const ParsedParameterVector& parameters() const { return params_; }

  private:
    const ParsedParameter* find(const std::string& name) const;
    ParsedParameterVector params_;
    FileLoc directiveLoc_;
};

}  // namespace lc
