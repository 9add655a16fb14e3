#include "persist/nn_io.h"

namespace fido::persist {

void check_activation(Reader& ar, nn::Activation a) {
  const auto code = static_cast<std::uint8_t>(a);
  if (!nn::is_valid_activation(code)) ar.fail({"unknown activation code ", code});
}

}  // namespace fido::persist
