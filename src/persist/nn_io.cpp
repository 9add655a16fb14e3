#include "persist/nn_io.h"

#include <string>

namespace fido::persist {

void check_activation(Reader& ar, nn::Activation a) {
  const auto code = static_cast<std::uint8_t>(a);
  if (!nn::is_valid_activation(code)) ar.fail("unknown activation code " + std::to_string(code));
}

}  // namespace fido::persist
