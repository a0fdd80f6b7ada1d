// Error types: library code throws these; only main() prints them and chooses the exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace gs {

/// Bad data or a failed operation on a file or stream (exit code 1).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A malformed command line or parameter value (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run parameter out of its range or unreadable. The message speaks of the physics ("time
/// step dt/t_c must be > 0"); `key` names the parameter as /parameters does, so that a command
/// layer can name its own flag or key.
class ParameterError : public UsageError {
 public:
  ParameterError(std::string key, const std::string& what) : UsageError(what), m_key(std::move(key)) {}
  const std::string& key() const { return m_key; }

 private:
  std::string m_key;
};

/// Renders a double with full precision for error messages, so the offending value is exact.
std::string show(double value);
/// Renders a measured value with 4 significant digits, for verdicts and reports.
std::string brief(double value);

}  // namespace gs
