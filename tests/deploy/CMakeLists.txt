# The deployment files, checked with the tools users run them with (deploy/install-deps.sh
# installs them), and run: the compose services as local processes (no Docker engine), the
# Slurm batch script on a single-node Slurm of the test's own (no cluster). Label `deploy`,
# part of the default test preset; the Slurm one is also `slurm`.
set(deploy_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME deploy.compose_config COMMAND ${deploy_dir}/check_compose.sh)
add_test(NAME deploy.k8s_kustomize COMMAND ${deploy_dir}/check_k8s.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
add_test(NAME deploy.shell_scripts COMMAND ${deploy_dir}/check_shell.sh)
add_test(NAME deploy.build_flags
  COMMAND ${deploy_dir}/check_build_flags.sh ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR})
add_test(NAME deploy.runtime_packages
  COMMAND ${deploy_dir}/check_runtime_packages.sh ${PROJECT_SOURCE_DIR}/docker/Dockerfile
          $<TARGET_FILE:longjump-master> $<TARGET_FILE:longjump-worker>)
add_test(NAME deploy.slurm_tasks
  COMMAND ${deploy_dir}/check_slurm_tasks.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
add_test(NAME deploy.compose_local
  COMMAND /usr/bin/python3 ${deploy_dir}/run_compose_local.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
add_test(NAME deploy.slurm_cluster
  COMMAND ${deploy_dir}/check_slurm_cluster.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(deploy.compose_config deploy.k8s_kustomize deploy.shell_scripts deploy.build_flags
  deploy.runtime_packages deploy.slurm_tasks deploy.compose_local PROPERTIES LABELS deploy TIMEOUT 180)
set_tests_properties(deploy.slurm_cluster PROPERTIES LABELS "deploy;slurm" TIMEOUT 300)
# Exit 77: the machine cannot give the test what it needs (the test says what).
set_tests_properties(deploy.compose_local deploy.slurm_cluster PROPERTIES SKIP_RETURN_CODE 77)
