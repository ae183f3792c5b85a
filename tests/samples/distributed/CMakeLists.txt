# samples/distributed: the Slurm array job and the Kubernetes Indexed Job run their shards through
# bake-shard.sh; here each task is run locally with the scheduler's index variable set.
add_test(NAME samples_distributed_bake
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/distributed_test.sh" "${TRILLIUM_SOURCE_ROOT}"
          $<TARGET_FILE:trillium_cli>)
set_tests_properties(samples_distributed_bake PROPERTIES LABELS samples TIMEOUT 300)
