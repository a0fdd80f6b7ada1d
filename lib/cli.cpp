#include "cli.hpp"

#include <boost/program_options/errors.hpp>
#include <cstdio>
#include <iostream>

#include "error.hpp"

namespace gs {

int run_command(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << " (see --help)\n";
    return exit_usage;
  } catch (const boost::program_options::error& e) {
    std::cerr << program << ": " << e.what() << " (see --help)\n";
    return exit_usage;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return exit_failure;
  }
}

void parse_range(const std::string& text, long count, long& first, long& last) {
  first = 0;
  last = count;
  if (text.empty()) return;
  const auto colon = text.find(':');
  auto number = [&](const std::string& s, long fallback) {
    if (s.empty()) return fallback;
    std::size_t used = 0;
    long value = 0;
    try {
      value = std::stol(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size()) throw UsageError("bad frame range '" + text + "'; expected A:B");
    return value < 0 ? count + value : value;
  };
  if (colon == std::string::npos) {
    first = number(text, 0);
    last = first + 1;
  } else {
    first = number(text.substr(0, colon), 0);
    last = number(text.substr(colon + 1), count);
  }
  first = std::max(0L, std::min(first, count));
  last = std::max(first, std::min(last, count));
}

}  // namespace gs
