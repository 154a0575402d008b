// Tokenizer for pbrt-v4 scene text: '#' comments, quoted strings with escapes, '[' ']', numbers and bare words.
// Every token knows its file:line:column. Tokens point into the tokenizer's buffer (no per-token allocation
// except for strings that contain escapes), so multi-megabyte inline arrays tokenize quickly.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "host/core/error.h"

namespace lc {

struct Token {
    enum Kind { End, Word, Number, String, LBracket, RBracket };
    Kind kind = End;
    std::string_view text;  // the raw text; for strings, the text between the quotes (escapes not decoded)
    std::string decoded;    // a string's value when it contained escapes
    bool hasEscapes = false;
    int line = 0, column = 0;

    // A string's value with escapes decoded; the raw text for other kinds.
    std::string_view value() const { return hasEscapes ? std::string_view(decoded) : text; }
};

class Tokenizer {
  public:
    // Reads a plain or gzip-compressed (by ".gz" name or gzip magic bytes) file. Throws SceneError at
    // `includedFrom` ("cannot open scene file '...'") when it cannot be read.
    static std::unique_ptr<Tokenizer> fromFile(const std::string& path, const FileLoc& includedFrom);
    // Tokenizes `text`; `name` is the file name used in locations.
    Tokenizer(std::string text, std::string name);

    // The next token (kind End at the end of the input). Throws SceneError for an unterminated string, a bad
    // escape or an unexpected character.
    Token next();
    const std::string& fileName() const { return name_; }
    FileLoc locOf(const Token& t) const { return FileLoc{name_, t.line, t.column}; }

  private:
    [[noreturn]] void fail(int line, int column, const std::string& message) const;

    std::string buffer_;
    std::string name_;
    size_t pos_ = 0;
    int line_ = 1;
    size_t lineStart_ = 0;  // buffer offset where the current line starts (column = pos - lineStart + 1)
};

// Reads a whole file, inflating it if it is gzip-compressed. Returns false when it cannot be opened or read.
// Every file the parser reads (parseFile, Include/Import, .spd spectra) comes through here.
bool readSceneFileText(const std::string& path, std::string* out);

// A hook that replaces readSceneFileText's disk access: it returns false (the file "cannot be opened") or fills
// `out`. The fuzz targets install one that refuses every path, so no input can make the parser open /dev/zero
// or a huge file. nullptr (the default) reads from disk.
using SceneFileHook = bool (*)(const std::string& path, std::string* out);
// Installs `hook` and returns the previous one. Process-wide: install it before parsing starts, not during.
SceneFileHook setSceneFileHook(SceneFileHook hook);

}  // namespace lc
