// pbrt-v4 scene-file parser: tokenizer plus directive dispatch to a ParserTarget (pbrt-v4's parser.h design).
#pragma once

#include <array>
#include <string>

#include "host/parser/params.h"

namespace lc {

// Receives the directives of a scene in order. Every call carries the directive's location.
class ParserTarget {
  public:
    virtual ~ParserTarget() = default;
    virtual void option(const std::string& name, const std::string& value, FileLoc loc) = 0;
    virtual void colorSpace(const std::string& name, FileLoc loc) = 0;
    virtual void identity(FileLoc loc) = 0;
    virtual void translate(float dx, float dy, float dz, FileLoc loc) = 0;
    virtual void scale(float sx, float sy, float sz, FileLoc loc) = 0;
    virtual void rotate(float angle, float ax, float ay, float az, FileLoc loc) = 0;
    virtual void lookAt(float ex, float ey, float ez, float lx, float ly, float lz, float ux, float uy, float uz,
                        FileLoc loc) = 0;
    virtual void concatTransform(const std::array<float, 16>& m, FileLoc loc) = 0;
    virtual void transform(const std::array<float, 16>& m, FileLoc loc) = 0;
    virtual void coordinateSystem(const std::string& name, FileLoc loc) = 0;
    virtual void coordSysTransform(const std::string& name, FileLoc loc) = 0;
    virtual void activeTransformAll(FileLoc loc) = 0;
    virtual void activeTransformEndTime(FileLoc loc) = 0;
    virtual void activeTransformStartTime(FileLoc loc) = 0;
    virtual void transformTimes(float start, float end, FileLoc loc) = 0;
    virtual void transformBegin(FileLoc loc) = 0;  // deprecated in pbrt-v4: the parser warns once
    virtual void transformEnd(FileLoc loc) = 0;
    virtual void reverseOrientation(FileLoc loc) = 0;

    virtual void camera(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void sampler(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void film(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void pixelFilter(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void integrator(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void accelerator(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void makeNamedMedium(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void mediumInterface(const std::string& inside, const std::string& outside, FileLoc loc) = 0;

    virtual void worldBegin(FileLoc loc) = 0;
    virtual void attributeBegin(FileLoc loc) = 0;
    virtual void attributeEnd(FileLoc loc) = 0;
    // target is one of "shape", "light", "material", "medium", "texture"
    virtual void attribute(const std::string& target, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void texture(const std::string& name, const std::string& type, const std::string& texName,
                         ParsedParameterVector params, FileLoc loc) = 0;
    virtual void material(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void makeNamedMaterial(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void namedMaterial(const std::string& name, FileLoc loc) = 0;
    virtual void lightSource(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void areaLightSource(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void shape(const std::string& name, ParsedParameterVector params, FileLoc loc) = 0;
    virtual void objectBegin(const std::string& name, FileLoc loc) = 0;
    virtual void objectEnd(FileLoc loc) = 0;
    virtual void objectInstance(const std::string& name, FileLoc loc) = 0;

    virtual void endOfFiles() = 0;
};

// A ParserTarget that sends every directive to one hook, `directive(loc)`: for targets that treat all directives
// alike (the --integrator spec rejects them, the fuzz harnesses count them) and override only a few.
class UniformParserTarget : public ParserTarget {
  public:
    void option(const std::string&, const std::string&, FileLoc loc) override { directive(loc); }
    void colorSpace(const std::string&, FileLoc loc) override { directive(loc); }
    void identity(FileLoc loc) override { directive(loc); }
    void translate(float, float, float, FileLoc loc) override { directive(loc); }
    void scale(float, float, float, FileLoc loc) override { directive(loc); }
    void rotate(float, float, float, float, FileLoc loc) override { directive(loc); }
    void lookAt(float, float, float, float, float, float, float, float, float, FileLoc loc) override {
        directive(loc);
    }
    void concatTransform(const std::array<float, 16>&, FileLoc loc) override { directive(loc); }
    void transform(const std::array<float, 16>&, FileLoc loc) override { directive(loc); }
    void coordinateSystem(const std::string&, FileLoc loc) override { directive(loc); }
    void coordSysTransform(const std::string&, FileLoc loc) override { directive(loc); }
    void activeTransformAll(FileLoc loc) override { directive(loc); }
    void activeTransformEndTime(FileLoc loc) override { directive(loc); }
    void activeTransformStartTime(FileLoc loc) override { directive(loc); }
    void transformTimes(float, float, FileLoc loc) override { directive(loc); }
    void transformBegin(FileLoc loc) override { directive(loc); }
    void transformEnd(FileLoc loc) override { directive(loc); }
    void reverseOrientation(FileLoc loc) override { directive(loc); }
    void camera(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void sampler(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void film(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void pixelFilter(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void integrator(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void accelerator(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void makeNamedMedium(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void mediumInterface(const std::string&, const std::string&, FileLoc loc) override { directive(loc); }
    void worldBegin(FileLoc loc) override { directive(loc); }
    void attributeBegin(FileLoc loc) override { directive(loc); }
    void attributeEnd(FileLoc loc) override { directive(loc); }
    void attribute(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void texture(const std::string&, const std::string&, const std::string&, ParsedParameterVector,
                 FileLoc loc) override {
        directive(loc);
    }
    void material(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void makeNamedMaterial(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void namedMaterial(const std::string&, FileLoc loc) override { directive(loc); }
    void lightSource(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void areaLightSource(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void shape(const std::string&, ParsedParameterVector, FileLoc loc) override { directive(loc); }
    void objectBegin(const std::string&, FileLoc loc) override { directive(loc); }
    void objectEnd(FileLoc loc) override { directive(loc); }
    void objectInstance(const std::string&, FileLoc loc) override { directive(loc); }
    void endOfFiles() override {}

  protected:
    virtual void directive(const FileLoc& loc) = 0;
};

// Parses a scene file (plain or .gz); Include/Import paths resolve against the including file's folder.
// Throws SceneError with file:line:column for every syntax error, unknown directive or bad parameter type.
// Conventions of what reaches the target:
// - Every FileLoc (directives and ParsedParameter::loc) names the file as opened: the path given to parseFile,
//   or for an included file the resolved path, so a consumer can take its folder to resolve "filename"s.
// - option(name, value): name without its type ("bool disablepixeljitter" -> "disablepixeljitter"), value as
//   written ("true", "7", or a string's text).
// - colorSpace(name): the name is checked (unknown -> error at it); the target calls setColorSpace.
// - "spectrum" parameters: numbers -> floats (pairs, checked even and increasing); a built-in name ->
//   strings; any other string is a .spd file, read now (path relative to the current file) into floats.
// - "bool" values accept true/false bare or quoted. Attribute parameters arrive with isDefault = true.
// - TransformBegin/End reach the target (with a one-time deprecation warning); WorldEnd is ignored.
// - Files (the scene, Include/Import, .spd) are read through readSceneFileText, whose setSceneFileHook
//   (host/parser/tokenizer.h) lets a fuzzer or sandbox refuse them: the read then fails with a SceneError.
void parseFile(ParserTarget* target, const std::string& filename);
// Parses scene text; `name` is used in error locations. Relative paths resolve against `baseDir`.
void parseString(ParserTarget* target, const std::string& text, const std::string& name = "<string>",
                 const std::string& baseDir = ".");

// Resolves a path from a scene file relative to the folder of the file being parsed (absolute paths unchanged).
std::string resolveScenePath(const std::string& baseDir, const std::string& path);

}  // namespace lc
