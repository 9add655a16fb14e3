# Tests of the simulator (include/fido/sim/), the benchmark tasks of docs/benchmark.md and the
# hardware tasks of docs/hardware-tasks.md.
fido_test(kinematics_test kinematics_test.cpp)
fido_test(sensors_test sensors_test.cpp)
fido_test(determinism_test determinism_test.cpp)
fido_test(render_test render_test.cpp)
fido_test(task_test task_test.cpp)
fido_test(hardware_bodies_test hardware_bodies_test.cpp)
fido_test(hardware_tasks_test hardware_tasks_test.cpp)
foreach(test kinematics_test sensors_test determinism_test render_test task_test
             hardware_bodies_test hardware_tasks_test)
  target_link_libraries(${test} PRIVATE fido::sim)
endforeach()
