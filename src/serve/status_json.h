// The JSON documents of docs/protocol.md: the status object and the world snapshot.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fido/serve/training_session.h"
#include "fido/sim/arm_scene.h"
#include "fido/sim/task.h"
#include "fido/sim/world.h"

namespace fido::serve {

nlohmann::json status_to_json(const SessionStatus& status);
// `view` is the snapshot's "view", and says whether it shows "light".
nlohmann::json world_to_json(const sim::World& world, const sim::SceneView& view);
// The snapshot of an arm (Thing Three): "body": "arm" and its "arm" object; `view` is the region
// seen from above.
nlohmann::json arm_to_json(const sim::ArmScene& arm, const sim::SceneView& view);

}  // namespace fido::serve
