// Settings of the many-light integrators: plain structs that list their parameters once.
//
// A settings struct S has a static member template `describe(S& or const S& settings, visitor)` that calls, for
// each parameter in order,
//   visitor.integer(name, field, meaning)           int field
//   visitor.real(name, field, meaning)              float field
//   visitor.boolean(name, field, meaning)           bool field
//   visitor.choice(name, field, options, meaning)   enum field, options {{"text", value}, ...}
//   visitor.optionalInteger(name, field, absent, meaning)  std::optional<int>; `absent` says what no value means
// The field's initial value is the parameter's default: it is written nowhere else. A host fills the struct from
// its own parameter store with a visitor of its own (the bundled host: SettingsReader in
// host/integrators/many_lights/host_adapter.h); parameterTable() gives the rows docs/lightcuts.md must show (a
// test compares them), and settingsText() the settings as "name value" text for logs and image metadata.
// `validate()` checks the values and names the parameter at fault, so the host can report the error where that
// parameter stands.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lc {

// One option of a choice parameter: the text a scene writes and the value it selects.
template <class Enum>
struct Choice {
    const char* text;
    Enum value;
};
template <class Enum>
using Choices = std::vector<Choice<Enum>>;

// A value that the module refuses, and the parameter that holds it.
struct SettingError {
    std::string parameter;
    std::string message;
};

// One row of a parameter table: what the documentation shows.
struct ParameterRow {
    std::string name, type, defaultText, meaning;
};

// The options of a choice as "a, b, c", for error messages.
template <class Enum>
std::string choiceList(const Choices<Enum>& options) {
    std::string list;
    for (const Choice<Enum>& c : options) list += (list.empty() ? "" : ", ") + std::string(c.text);
    return list;
}

// A value as its parameter text: %g for floats (0.0001, 0.25), the option's text for choices.
inline std::string valueText(int v) { return std::to_string(v); }
inline std::string valueText(bool v) { return v ? "true" : "false"; }
inline std::string valueText(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", double(v));
    return buf;
}
template <class Enum>
std::string valueText(Enum v, const Choices<Enum>& options) {
    for (const Choice<Enum>& c : options)
        if (c.value == v) return c.text;
    return "?";
}

namespace detail {
// Collects name, type, value and meaning of every parameter; shared by parameterTable and settingsText.
struct RowCollector {
    std::vector<ParameterRow> rows;
    void integer(const char* name, int v, const char* meaning) { add(name, "integer", valueText(v), meaning); }
    void real(const char* name, float v, const char* meaning) { add(name, "float", valueText(v), meaning); }
    void boolean(const char* name, bool v, const char* meaning) { add(name, "bool", valueText(v), meaning); }
    template <class Enum>
    void choice(const char* name, const Enum& v, const Choices<Enum>& options, const char* meaning) {
        add(name, "string", valueText(v, options), meaning);
    }
    void optionalInteger(const char* name, const std::optional<int>& v, const char* absent, const char* meaning) {
        add(name, "integer", v ? valueText(*v) : std::string(absent), meaning);
    }
    void add(const char* name, const char* type, std::string value, const char* meaning) {
        rows.push_back({name, type, std::move(value), meaning});
    }
};
}  // namespace detail

// The parameters of a settings struct with their defaults (the values of a default-constructed struct).
template <class Settings>
std::vector<ParameterRow> parameterTable() {
    const Settings defaults;
    detail::RowCollector c;
    Settings::describe(defaults, c);
    return c.rows;
}

// "name value" for every parameter, in describe() order.
template <class Settings>
std::string settingsText(const Settings& s) {
    detail::RowCollector c;
    Settings::describe(s, c);
    std::string text;
    for (const ParameterRow& r : c.rows) text += (text.empty() ? "" : " ") + r.name + " " + r.defaultText;
    return text;
}

}  // namespace lc
