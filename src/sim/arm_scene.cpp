#include "fido/sim/arm_scene.h"

namespace fido::sim {

void describe_arm(const ThingThree& arm, ArmScene& scene) {
  scene.config = arm.config();
  scene.joints = arm.joints();
  scene.points = arm.points();
  scene.sonar = arm.reading().sonar;
  scene.ball = arm.ball();
}

}  // namespace fido::sim
