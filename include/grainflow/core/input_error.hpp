#pragma once
// Bad input names the field, the value and the allowed range; the front end turns it into
// a one-line message and exit status 2.
#include <stdexcept>
#include <string>

namespace grainflow {

class InputError : public std::runtime_error {
 public:
  InputError(std::string field, const std::string& message)
      : std::runtime_error(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// A run that blew up (NaN, runaway overlap): not the user's input, a numerical failure.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace grainflow
