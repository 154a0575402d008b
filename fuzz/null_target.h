// A ParserTarget that only counts directives: the fuzz harnesses override what they look at.
#pragma once

#include "host/parser/parser.h"

namespace lc {

class NullParserTarget : public ParserTarget {
  public:
    int directives() const { return directives_; }

    void option(const std::string&, const std::string&, FileLoc loc) override { seen(loc); }
    void colorSpace(const std::string&, FileLoc loc) override { seen(loc); }
    void identity(FileLoc loc) override { seen(loc); }
    void translate(float, float, float, FileLoc loc) override { seen(loc); }
    void scale(float, float, float, FileLoc loc) override { seen(loc); }
    void rotate(float, float, float, float, FileLoc loc) override { seen(loc); }
    void lookAt(float, float, float, float, float, float, float, float, float, FileLoc loc) override { seen(loc); }
    void concatTransform(const std::array<float, 16>&, FileLoc loc) override { seen(loc); }
    void transform(const std::array<float, 16>&, FileLoc loc) override { seen(loc); }
    void coordinateSystem(const std::string&, FileLoc loc) override { seen(loc); }
    void coordSysTransform(const std::string&, FileLoc loc) override { seen(loc); }
    void activeTransformAll(FileLoc loc) override { seen(loc); }
    void activeTransformEndTime(FileLoc loc) override { seen(loc); }
    void activeTransformStartTime(FileLoc loc) override { seen(loc); }
    void transformTimes(float, float, FileLoc loc) override { seen(loc); }
    void transformBegin(FileLoc loc) override { seen(loc); }
    void transformEnd(FileLoc loc) override { seen(loc); }
    void reverseOrientation(FileLoc loc) override { seen(loc); }
    void camera(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void sampler(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void film(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void pixelFilter(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void integrator(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void accelerator(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void makeNamedMedium(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void mediumInterface(const std::string&, const std::string&, FileLoc loc) override { seen(loc); }
    void worldBegin(FileLoc loc) override { seen(loc); }
    void attributeBegin(FileLoc loc) override { seen(loc); }
    void attributeEnd(FileLoc loc) override { seen(loc); }
    void attribute(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void texture(const std::string&, const std::string&, const std::string&, ParsedParameterVector,
                 FileLoc loc) override {
        seen(loc);
    }
    void material(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void makeNamedMaterial(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void namedMaterial(const std::string&, FileLoc loc) override { seen(loc); }
    void lightSource(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void areaLightSource(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void shape(const std::string&, ParsedParameterVector, FileLoc loc) override { seen(loc); }
    void objectBegin(const std::string&, FileLoc loc) override { seen(loc); }
    void objectEnd(FileLoc loc) override { seen(loc); }
    void objectInstance(const std::string&, FileLoc loc) override { seen(loc); }
    void endOfFiles() override {}

  protected:
    void seen(const FileLoc&) { ++directives_; }

  private:
    int directives_ = 0;
};

}  // namespace lc
