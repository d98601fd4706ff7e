#pragma once
// The error users see: a message (already holding file:line:col where there is one) and exit 1.
#include <stdexcept>
#include <string>

namespace warpreel {

/// Bad input or a failed operation the user can fix; main prints "error: <what>" and exits 1.
struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace warpreel
