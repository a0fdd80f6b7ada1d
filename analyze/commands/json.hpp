// The JSON of gs-analyze's reports, written by one library (nlohmann-json): keys in insertion
// order, numbers that read back exactly, null for a value that is not finite (a rejected fit).
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gs::analyze {

/// An object built key by key.
class Json {
 public:
  using Value = nlohmann::ordered_json;

  Json& number(const std::string& key, double v) {
    m_value[key] = finite(v);
    return *this;
  }
  Json& integer(const std::string& key, long long v) {
    m_value[key] = v;
    return *this;
  }
  Json& text(const std::string& key, const std::string& v) {
    m_value[key] = v;
    return *this;
  }
  Json& boolean(const std::string& key, bool v) {
    m_value[key] = v;
    return *this;
  }
  Json& array(const std::string& key, const std::vector<double>& v) {
    Value a = Value::array();
    for (double x : v) a.push_back(finite(x));
    m_value[key] = std::move(a);
    return *this;
  }
  Json& object(const std::string& key, const Json& v) {
    m_value[key] = v.m_value;
    return *this;
  }
  Json& objects(const std::string& key, const std::vector<Json>& v) {
    Value a = Value::array();
    for (const Json& x : v) a.push_back(x.m_value);
    m_value[key] = std::move(a);
    return *this;
  }
  const Value& value() const { return m_value; }
  std::string str() const { return m_value.dump(2); }

 private:
  static Value finite(double v) { return std::isfinite(v) ? Value(v) : Value(nullptr); }
  Value m_value = Value::object();
};

/// An array of objects, as a report.
inline std::string json_array(const std::vector<Json>& items) {
  Json::Value a = Json::Value::array();
  for (const Json& x : items) a.push_back(x.value());
  return a.dump(2);
}

}  // namespace gs::analyze
