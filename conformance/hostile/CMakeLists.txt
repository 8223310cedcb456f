# The hostile-input suite (issue 17): about a hundred adversarial command lines in one script, run as two
# shards side by side (label `hostile`; part of ./ci/test).
foreach(shard 0 1)
  add_test(NAME hostile.shard${shard}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.sh $<TARGET_FILE:mpshade> ${shard} 2
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(hostile.shard${shard} PROPERTIES LABELS "hostile;cli" TIMEOUT 300)
endforeach()
