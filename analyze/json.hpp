// The JSON writer of gs-analyze's reports: flat objects, keys in insertion order, full precision.
#pragma once

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace gs::analyze {

/// Escapes text for a JSON string literal (quotes, backslashes, control characters).
inline std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
      continue;
    }
    out += c;
  }
  return out;
}

/// Small JSON writer for flat summaries: keys in insertion order, numbers at full precision.
class Json {
 public:
  Json& number(const std::string& key, double v) {
    item(key) << (std::isfinite(v) ? format(v) : "null");
    return *this;
  }
  Json& text(const std::string& key, const std::string& v) {
    item(key) << '"' << json_escape(v) << '"';
    return *this;
  }
  Json& boolean(const std::string& key, bool v) {
    item(key) << (v ? "true" : "false");
    return *this;
  }
  Json& array(const std::string& key, const std::vector<double>& v) {
    auto& out = item(key);
    out << '[';
    for (std::size_t k = 0; k < v.size(); ++k)
      out << (k ? ", " : "") << (std::isfinite(v[k]) ? format(v[k]) : "null");
    out << ']';
    return *this;
  }
  /// Nests a JSON value, indenting its lines one level deeper.
  Json& raw(const std::string& key, const std::string& json) {
    auto& out = item(key);
    for (char c : json) {
      out << c;
      if (c == '\n') out << "  ";
    }
    return *this;
  }
  std::string str() const { return "{" + m_body.str() + (m_first ? "}" : "\n}"); }

 private:
  static std::string format(double v) {
    std::ostringstream s;
    s << std::setprecision(17) << v;
    return s.str();
  }
  std::ostream& item(const std::string& key) {
    m_body << (m_first ? "\n  \"" : ",\n  \"") << key << "\": ";
    m_first = false;
    return m_body;
  }
  std::ostringstream m_body;
  bool m_first = true;
};

}  // namespace gs::analyze
