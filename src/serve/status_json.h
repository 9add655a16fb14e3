// The JSON documents of docs/protocol.md: the status object and the world snapshot.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fido/serve/training_session.h"
#include "fido/sim/world.h"

namespace fido::serve {

nlohmann::json status_to_json(const SessionStatus& status);
// `task` picks what the snapshot's "view" and "light" show.
nlohmann::json world_to_json(const sim::World& world, const std::string& task);

}  // namespace fido::serve
