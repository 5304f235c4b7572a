#pragma once
// Error types shared by every module. Expected outcomes (no plane, IK failed) are statuses in result
// structs; these exceptions are for misuse and malformed input.
#include <stdexcept>
#include <string>

namespace ara::core {

/// Malformed input from a user: a file, a config value, a command-line argument. The `ara` program
/// maps it to exit code 2. The message names what was wrong and the offending value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter struct failed validate(): the message names the field and its value.
class ParameterError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace ara::core
