# canyon-server under the DDS Security profile (scripts/make-security, config/cyclonedds-secure.xml):
# a permitted client's samples and control requests take effect, an open participant's, a rogue
# PKI's and an identity without a grant have none. DDS domain 92 ($CANYON_EVAL_DOMAIN + 2), loopback.
if(TARGET canyon-server AND TARGET canyon-replay AND TARGET canyon-ctl AND TARGET canyon-record AND TARGET canyon-sim)
  add_test(NAME security.only_permitted_participants
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/only_permitted_participants.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/only_permitted_participants 92)
  set_tests_properties(security.only_permitted_participants PROPERTIES LABELS "security;dds" TIMEOUT 300)
endif()
