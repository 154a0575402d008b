#include "host/parser/tokenizer.h"

#include <zlib.h>

#include <cstdio>

namespace lc {

namespace {

bool endsWith(const std::string& s, const char* suffix) {
    size_t n = std::char_traits<char>::length(suffix);
    return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

bool readGzip(const std::string& path, std::string* out) {
    gzFile f = gzopen(path.c_str(), "rb");
    if (!f) return false;
    gzbuffer(f, 1 << 17);
    std::string text;
    char chunk[1 << 16];
    for (;;) {
        int n = gzread(f, chunk, sizeof(chunk));
        if (n < 0) {
            gzclose(f);
            return false;
        }
        if (n == 0) break;
        text.append(chunk, size_t(n));
    }
    gzclose(f);
    *out = std::move(text);
    return true;
}

bool readPlain(const std::string& path, std::string* out) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    std::string text;
    if (std::fseek(f, 0, SEEK_END) == 0) {
        long size = std::ftell(f);
        if (size > 0) text.reserve(size_t(size));
        std::fseek(f, 0, SEEK_SET);
    }
    char chunk[1 << 16];
    size_t n;
    while ((n = std::fread(chunk, 1, sizeof(chunk), f)) > 0) text.append(chunk, n);
    bool ok = !std::ferror(f);
    std::fclose(f);
    if (ok) *out = std::move(text);
    return ok;
}

inline bool isSpace(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
inline bool isAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
inline bool isDigit(char c) { return c >= '0' && c <= '9'; }
// Characters that may continue a number or a bare word ("1e-5", "-.5", "WorldBegin").
inline bool isWordChar(char c) { return isAlpha(c) || isDigit(c) || c == '.' || c == '+' || c == '-'; }

SceneFileHook sceneFileHook = nullptr;

}  // namespace

SceneFileHook setSceneFileHook(SceneFileHook hook) {
    SceneFileHook previous = sceneFileHook;
    sceneFileHook = hook;
    return previous;
}

bool readSceneFileText(const std::string& path, std::string* out) {
    if (sceneFileHook) return sceneFileHook(path, out);
    bool gz = endsWith(path, ".gz");
    if (!gz) {
        // gzip magic bytes: a compressed file without the .gz suffix still reads.
        if (FILE* f = std::fopen(path.c_str(), "rb")) {
            unsigned char magic[2] = {0, 0};
            size_t n = std::fread(magic, 1, 2, f);
            std::fclose(f);
            gz = n == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
        } else {
            return false;
        }
    }
    return gz ? readGzip(path, out) : readPlain(path, out);
}

std::unique_ptr<Tokenizer> Tokenizer::fromFile(const std::string& path, const FileLoc& includedFrom) {
    std::string text;
    if (!readSceneFileText(path, &text)) errorAt(includedFrom, "cannot open scene file '" + path + "'");
    return std::make_unique<Tokenizer>(std::move(text), path);
}

Tokenizer::Tokenizer(std::string text, std::string name) : buffer_(std::move(text)), name_(std::move(name)) {}

void Tokenizer::fail(int line, int column, const std::string& message) const {
    errorAt(FileLoc{name_, line, column}, message);
}

Token Tokenizer::next() {
    const char* s = buffer_.data();
    const size_t n = buffer_.size();
    // Skip whitespace and comments, counting lines.
    while (pos_ < n) {
        char c = s[pos_];
        if (c == '\n') {
            ++pos_;
            ++line_;
            lineStart_ = pos_;
        } else if (isSpace(c)) {
            ++pos_;
        } else if (c == '#') {
            while (pos_ < n && s[pos_] != '\n') ++pos_;
        } else {
            break;
        }
    }
    Token t;
    t.line = line_;
    t.column = int(pos_ - lineStart_) + 1;
    if (pos_ >= n) return t;  // End

    char c = s[pos_];
    size_t start = pos_;
    if (c == '[' || c == ']') {
        t.kind = c == '[' ? Token::LBracket : Token::RBracket;
        t.text = std::string_view(s + pos_, 1);
        ++pos_;
        return t;
    }
    if (c == '"') {
        t.kind = Token::String;
        ++pos_;
        size_t contentStart = pos_;
        while (pos_ < n && s[pos_] != '"') {
            if (s[pos_] == '\n') fail(t.line, t.column, "unterminated string");
            if (s[pos_] == '\\') {
                t.hasEscapes = true;
                ++pos_;  // the escaped character, checked below
                if (pos_ >= n || s[pos_] == '\n') fail(t.line, t.column, "unterminated string");
            }
            ++pos_;
        }
        if (pos_ >= n) fail(t.line, t.column, "unterminated string");
        t.text = std::string_view(s + contentStart, pos_ - contentStart);
        ++pos_;  // closing quote
        if (t.hasEscapes) {
            t.decoded.reserve(t.text.size());
            for (size_t i = 0; i < t.text.size(); ++i) {
                char ch = t.text[i];
                if (ch != '\\') {
                    t.decoded.push_back(ch);
                    continue;
                }
                char e = t.text[++i];
                switch (e) {
                    case 'n':
                        t.decoded.push_back('\n');
                        break;
                    case 't':
                        t.decoded.push_back('\t');
                        break;
                    case 'r':
                        t.decoded.push_back('\r');
                        break;
                    case 'b':
                        t.decoded.push_back('\b');
                        break;
                    case 'f':
                        t.decoded.push_back('\f');
                        break;
                    case '\\':
                        t.decoded.push_back('\\');
                        break;
                    case '"':
                        t.decoded.push_back('"');
                        break;
                    case '\'':
                        t.decoded.push_back('\'');
                        break;
                    default: {
                        int col = t.column + 1 + int(i);  // column of the escaped character
                        fail(t.line, col, std::string("unknown escape sequence '\\") + e + "' in string");
                    }
                }
            }
        }
        return t;
    }
    if (isDigit(c) || c == '-' || c == '+' || c == '.' || isAlpha(c)) {
        t.kind = isAlpha(c) ? Token::Word : Token::Number;
        while (pos_ < n && isWordChar(s[pos_])) ++pos_;
        t.text = std::string_view(s + start, pos_ - start);
        return t;
    }
    std::string shown;
    if (c >= 0x20 && c < 0x7f) {
        shown = std::string("'") + c + "'";
    } else {
        char hex[8];
        std::snprintf(hex, sizeof(hex), "0x%02x", unsigned(static_cast<unsigned char>(c)));
        shown = hex;
    }
    fail(t.line, t.column, "unexpected character " + shown);
}

}  // namespace lc
