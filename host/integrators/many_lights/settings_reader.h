// Fills a settings struct of the many-light module (integrator/settings.h) from the scene's tracked parameter
// dictionary: each parameter the struct describes is looked up with the struct's own value as the default (so
// every lookup marks the parameter used, and checkUnused() still reports the rest), and a value the module
// refuses is an error at the line of the parameter that holds it.
#pragma once

#include "host/core/error.h"
#include "host/parser/params.h"
#include "integrator/settings.h"

namespace lc {

class SettingsReader {
  public:
    explicit SettingsReader(const ParameterDictionary& params) : params_(params) {}

    void integer(const char* name, int& field, const char*) { field = params_.getOneInt(name, field); }
    void real(const char* name, float& field, const char*) { field = params_.getOneFloat(name, field); }
    void boolean(const char* name, bool& field, const char*) { field = params_.getOneBool(name, field); }
    template <class Enum>
    void choice(const char* name, Enum& field, const Choices<Enum>& options, const char*) {
        std::string text = params_.getOneString(name, valueText(field, options));
        for (const Choice<Enum>& c : options)
            if (text == c.text) {
                field = c.value;
                return;
            }
        errorAt(params_.locationOf(name),
                "unknown \"" + std::string(name) + "\" \"" + text + "\" (" + choiceList(options) + ")");
    }
    void optionalInteger(const char* name, std::optional<int>& field, const char*, const char*) {
        if (params_.has(name)) field = params_.getOneInt(name, 0);
    }

  private:
    const ParameterDictionary& params_;
};

// The settings of type S that the parameters give (defaults where absent); errors name the parameter's line.
template <class S>
S readSettings(const ParameterDictionary& params) {
    S s;
    SettingsReader reader(params);
    S::describe(s, reader);
    if (std::optional<SettingError> e = s.validate()) errorAt(params.locationOf(e->parameter), e->message);
    return s;
}

}  // namespace lc
