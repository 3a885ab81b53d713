# Sweeps beyond one machine (label: cluster): task lists, kills and resubmission without a
# scheduler; GNU parallel locally and through --sshloginfile; a real single-node Slurm on
# loopback (munged, slurmctld, slurmd as root; skipped with exit 77 only where it cannot start).
set(VT_CLUSTER_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME cluster_tasks
         COMMAND bash ${VT_CLUSTER_DIR}/test_tasks.sh $<TARGET_FILE:vtube> ${CMAKE_SOURCE_DIR})
add_test(NAME cluster_parallel
         COMMAND bash ${VT_CLUSTER_DIR}/test_parallel.sh $<TARGET_FILE:vtube> ${CMAKE_SOURCE_DIR})
add_test(NAME cluster_slurm
         COMMAND bash ${VT_CLUSTER_DIR}/test_slurm.sh $<TARGET_FILE:vtube> ${CMAKE_SOURCE_DIR})
set_tests_properties(cluster_tasks cluster_parallel PROPERTIES LABELS "cluster" TIMEOUT 180)
set_tests_properties(cluster_slurm PROPERTIES LABELS "cluster" TIMEOUT 300 SKIP_RETURN_CODE 77)
