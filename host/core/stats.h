// Machine-readable run statistics (--stats FILE.json): numbers, strings and arrays by name, written as JSON.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace lc {

class Stats {
  public:
    void set(const std::string& key, double value) { numbers_[key] = value; }
    void set(const std::string& key, const std::string& value) { strings_[key] = value; }
    void setArray(const std::string& key, std::vector<double> values) { arrays_[key] = std::move(values); }
    void add(const std::string& key, double value) { numbers_[key] += value; }
    double number(const std::string& key) const;
    bool has(const std::string& key) const { return numbers_.count(key) || strings_.count(key); }
    std::string toJson() const;

  private:
    std::map<std::string, double> numbers_;
    std::map<std::string, std::string> strings_;
    std::map<std::string, std::vector<double>> arrays_;
};

}  // namespace lc
