// A ParserTarget that only counts directives: the fuzz harnesses override what they look at.
#pragma once

#include "host/parser/parser.h"

namespace lc {

class NullParserTarget : public UniformParserTarget {
  public:
    int directives() const { return directives_; }

  protected:
    void directive(const FileLoc&) override { ++directives_; }

  private:
    int directives_ = 0;
};

}  // namespace lc
