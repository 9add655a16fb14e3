#include "persist/learner_io.h"

namespace fido::persist {

void check_writer(Reader& ar, const std::string& writer) {
  if (writer.size() > kMaxWriterLength) {
    ar.fail({"corrupted: the writer's name is ", writer.size(), " bytes long"});
  }
  for (char c : writer) {
    if (c < 0x20 || c > 0x7e) ar.fail("corrupted: the writer's name is not printable text");
  }
}

Provenance read_provenance(std::span<const std::uint8_t> bytes, const std::string& source) {
  const Frame frame = open_frame(bytes, source);
  ByteReader in(frame.payload, source);
  Reader ar(in, frame.version);
  Provenance provenance;
  ar(provenance, "provenance");
  return provenance;
}

}  // namespace fido::persist
