# A one-node Slurm cluster started by the test itself (munged, slurmctld, slurmd from the
# Debian packages slurm-wlm and munge, which ./setup.sh test installs): a 4-task job array
# through bench/slurm/submit.sh over 40 scenes, byte-identical to one batch, then a
# re-submission with --skip-unchanged that renders nothing (docs/scale.md).
add_test(NAME slurm.array_matches_one_batch
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/slurm_array_test.sh $<TARGET_FILE:gltf-preview> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/slurm-test)
set_tests_properties(slurm.array_matches_one_batch PROPERTIES TIMEOUT 600)
