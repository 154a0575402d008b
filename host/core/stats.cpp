#include "host/core/stats.h"

#include <cmath>
#include <cstdio>

namespace lc {

double Stats::number(const std::string& key) const {
    auto it = numbers_.find(key);
    return it == numbers_.end() ? 0.0 : it->second;
}

static std::string jsonNumber(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[64];
    if (v == std::floor(v) && std::abs(v) < 1e15)
        std::snprintf(buf, sizeof(buf), "%.0f", v);
    else
        std::snprintf(buf, sizeof(buf), "%.9g", v);
    return buf;
}

static std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof(buf), "\\u%04x", c);
                    out += buf;
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

std::string Stats::toJson() const {
    std::string out = "{\n";
    bool first = true;
    auto sep = [&] {
        out += first ? "  " : ",\n  ";
        first = false;
    };
    for (const auto& [k, v] : numbers_) {
        sep();
        out += jsonString(k) + ": " + jsonNumber(v);
    }
    for (const auto& [k, v] : strings_) {
        sep();
        out += jsonString(k) + ": " + jsonString(v);
    }
    for (const auto& [k, v] : arrays_) {
        sep();
        out += jsonString(k) + ": [";
        for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + jsonNumber(v[i]);
        out += "]";
    }
    return out + "\n}\n";
}

}  // namespace lc
