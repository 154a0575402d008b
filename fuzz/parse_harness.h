// What the libFuzzer targets run on one input, shared with tests/parser/test_fuzz_regressions.cpp so the normal
// (gcc) test suite replays every input the fuzzer ever crashed on through exactly the same code.
#pragma once

#include <stdexcept>
#include <string>

namespace lc {

// How an input ended. A SceneError is the expected outcome for bad input; any other exception escapes the
// harness functions (and is a finding), as do crashes and sanitizer reports.
struct HarnessResult {
    bool skipped = false;     // refused before parsing (too large, or it names files: see exerciseSceneLoader)
    bool sceneError = false;  // ended in a SceneError
    std::string message;      // the SceneError's text
    int directives = 0;       // directives the parser delivered before the end or the error
    int triangles = 0;        // exercisePlyReader: triangles of the mesh it read
};

// Thrown when the harness sees the parser or the dictionary break one of its documented promises (a value
// lookup that returns a negative color, a toString() that does not parse back to the same parameters, ...).
// Deliberately not a SceneError: the fuzzer reports it as a crash.
class HarnessInvariantError : public std::logic_error {
  public:
    using std::logic_error::logic_error;
};

// Makes every scene-side file read (Include/Import, .spd spectra) fail as a missing file does, through
// setSceneFileHook, and silences warnings. Call once before the first input; the harness functions call it too.
void installFuzzFileGuard();

// Tokenizes and parses `text` with parseString into a ParserTarget that, for every directive with parameters,
// builds a ParameterDictionary (with the Attribute defaults in force), looks every parameter up by every type
// the dictionary offers, checks the results against the dictionary's documented promises, round-trips
// toString() through the parser, and finally calls checkUnused().
HarnessResult exerciseParser(const std::string& text);

}  // namespace lc
