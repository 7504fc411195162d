// One refused field of a parameter struct: the error a plant's, controller's or block's
// validate() throws, carrying the field's name as data so that a config reader reports it
// against the key the user wrote ("FILE: platform.head.mass: must be > 0"), not against the
// section that holds it (issue 11 item 7, one error format). The fields carry their config
// keys' names, so the field is the key below the node the struct was read from.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace saccade::model {

class FieldError : public std::invalid_argument {
 public:
  /// what() reads "<owner>.<field> <message>" for a caller without a config
  /// ("PidParams.kp must be finite (got nan)").
  FieldError(std::string_view owner, std::string field, std::string message)
      : std::invalid_argument(std::string(owner) + "." + field + " " + message),
        owner_(owner),
        field_(std::move(field)),
        message_(std::move(message)) {}

  /// The field's dotted name below the struct ("head.mass", "pan.resistance").
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  /// What is wrong with it ("must be finite and > 0 (got -1)").
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

  /// The same refusal seen from an enclosing struct `owner` that holds this one as `member`:
  /// the pan motor's "resistance" becomes PanTiltParams' "pan.resistance".
  [[nodiscard]] FieldError within(std::string_view owner, std::string_view member) const {
    return FieldError(owner, std::string(member) + "." + field_, message_);
  }

 private:
  std::string owner_, field_, message_;
};

}  // namespace saccade::model
