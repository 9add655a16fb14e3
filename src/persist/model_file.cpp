#include "fido/model_file.h"

#include "persist/model_format.h"

namespace fido {

void write_model_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes) {
  persist::write_file_atomically(file, bytes);
}

}  // namespace fido
