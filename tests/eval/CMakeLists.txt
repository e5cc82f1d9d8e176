# End-to-end check of the evaluation path: a short simulated log through canyon-offline --record
# and canyon-eval (tables equal to canyon-offline's, every plot made, bad inputs refused).
if(TARGET canyon-eval AND TARGET canyon-offline AND TARGET canyon_sim)
  add_executable(canyon_eval_simulate simulate_with_errors_main.cpp)
  target_link_libraries(canyon_eval_simulate PRIVATE canyon_sim canyon_eval fmt::fmt)
  add_test(NAME eval.offline_record_then_eval
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/offline_record_then_eval.sh
                   $<TARGET_FILE:canyon_eval_simulate> $<TARGET_FILE:canyon-offline> $<TARGET_FILE:canyon-eval>
                   ${CMAKE_CURRENT_BINARY_DIR}/offline_record_then_eval)
  set_tests_properties(eval.offline_record_then_eval PROPERTIES LABELS eval TIMEOUT 900)
endif()

# The full loop over DDS (scripts/serve-and-evaluate) against canyon-offline, with a killed and
# resumed replay. DDS domain 90, loopback config.
if(TARGET canyon-server AND TARGET canyon-replay AND TARGET canyon-record AND TARGET canyon-eval AND TARGET canyon-sim)
  add_test(NAME eval.dds_loop_equals_offline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_loop_equals_offline.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/dds_loop_equals_offline 90)
  set_tests_properties(eval.dds_loop_equals_offline PROPERTIES LABELS eval TIMEOUT 600)
endif()

# canyon-server killed (SIGKILL) mid-stream and restarted on its journal: the recording across the
# crash equals canyon-offline's, nothing lost or doubled. DDS domain 91, loopback config.
if(TARGET canyon-server AND TARGET canyon-replay AND TARGET canyon-record AND TARGET canyon-sim)
  add_test(NAME eval.server_crash_equals_offline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server_crash_equals_offline.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/server_crash_equals_offline 91)
  set_tests_properties(eval.server_crash_equals_offline PROPERTIES LABELS eval TIMEOUT 300)
endif()
