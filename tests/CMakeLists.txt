find_package(GTest REQUIRED)
include(GoogleTest)

function(saferl_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE saferl GTest::gtest GTest::gtest_main saferl_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# the layers' include views (cmake/Layers.cmake): each layer sees only the layers it uses
add_test(NAME layers.views_hold COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
  -DLAYERS_DIR=${PROJECT_BINARY_DIR}/layers -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DLAYERS=${SAFERL_LAYERS}"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)

saferl_test(test_cpo_dual test_cpo_dual.cpp)
saferl_test(test_conjugate_gradient test_conjugate_gradient.cpp)
saferl_test(test_line_search test_line_search.cpp)
saferl_test(test_mlp test_mlp.cpp)
saferl_test(test_gaussian_policy test_gaussian_policy.cpp)
saferl_test(test_adam test_adam.cpp)
saferl_test(test_algorithms test_algorithms.cpp)
saferl_test(test_rl test_rl.cpp)
# one file per algorithm's tests (and the machinery they share), found by name
file(GLOB SAFERL_ALGORITHM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/algos/*.cpp)
saferl_test(test_algos ${SAFERL_ALGORITHM_TESTS})

# counts heap allocations by wrapping the C allocator at link time: possible only when the
# library's objects are linked into the test (static library)
if(NOT BUILD_SHARED_LIBS AND NOT SAFERL_SANITIZE)  # (sanitizers bring allocators of their own)
  saferl_test(test_no_allocation test_no_allocation.cpp)
  target_link_options(test_no_allocation PRIVATE
    -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free
    -Wl,--wrap=posix_memalign -Wl,--wrap=aligned_alloc)
endif()

# the command line: the demo runs one CPO update end to end, and bad input is named
add_test(NAME cli.demo_runs_a_cpo_update COMMAND saferl_cli demo --samples 5000 --c 0.05)
set_tests_properties(cli.demo_runs_a_cpo_update PROPERTIES
  PASS_REGULAR_EXPRESSION "line search: accepted fraction")
add_test(NAME cli.demo_two_constraints COMMAND saferl_cli demo --samples 5000 --c -0.01 0.02)
set_tests_properties(cli.demo_two_constraints PROPERTIES
  PASS_REGULAR_EXPRESSION "nu = \\[[0-9.e+-]+, [0-9.e+-]+\\]")
add_test(NAME cli.demo_rejects_bad_fraction COMMAND saferl_cli demo --fvp-fraction 2)
set_tests_properties(cli.demo_rejects_bad_fraction PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.demo_names_bad_fraction COMMAND saferl_cli demo --fvp-fraction 2)
set_tests_properties(cli.demo_names_bad_fraction PROPERTIES
  PASS_REGULAR_EXPRESSION "--fvp-fraction must be in")

saferl_test(test_envs test_envs.cpp)
add_test(NAME cli.rollout_writes_csv COMMAND saferl_cli rollout --env SafetyHopperVelocity-v1
  --episodes 2 --seed 1 --out ${CMAKE_CURRENT_BINARY_DIR}/rollout.csv)
set_tests_properties(cli.rollout_writes_csv PROPERTIES PASS_REGULAR_EXPRESSION "wrote [0-9]+ steps of 2 episode")
add_test(NAME cli.rollout_csv_columns COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/rollout.csv)
set_tests_properties(cli.rollout_csv_columns PROPERTIES DEPENDS cli.rollout_writes_csv
  PASS_REGULAR_EXPRESSION "^episode,step,reward,cost,terminated,truncated,x,y,vx,vy,obs_0,.*obs_10,act_0,act_1,act_2\n")
add_test(NAME cli.envs_lists_every_environment COMMAND saferl_cli envs)
set_tests_properties(cli.envs_lists_every_environment PROPERTIES
  PASS_REGULAR_EXPRESSION "SafetyAntVelocity-v1 +27 +8 +1000")
add_test(NAME cli.envs_prints_mjcf COMMAND saferl_cli envs --xml SafetySwimmerVelocity-v1)
set_tests_properties(cli.envs_prints_mjcf PROPERTIES PASS_REGULAR_EXPRESSION "<mujoco model=\"swimmer\">")
add_test(NAME cli.unknown_env_is_named COMMAND saferl_cli envs --xml Nope)
set_tests_properties(cli.unknown_env_is_named PROPERTIES PASS_REGULAR_EXPRESSION "unknown environment 'Nope'")

saferl_test(test_training test_training.cpp)
saferl_test(test_files test_files.cpp)
saferl_test(test_external test_external.cpp)
if(TARGET saferl_cli_commands)
  # the commands themselves, in process: every file they write through the injected faults
  saferl_test(test_command_writes test_command_writes.cpp)
  target_link_libraries(test_command_writes PRIVATE saferl_cli_commands)
  target_include_directories(test_command_writes PRIVATE ${PROJECT_SOURCE_DIR}/apps/saferl)
endif()
# hostile names, a run's own files as outputs, its lock, a full disk: the command line end to end
add_test(NAME cli.files_and_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/files_and_names.sh
  $<TARGET_FILE:saferl_cli> ${CMAKE_CURRENT_BINARY_DIR}/files-and-names)
set_tests_properties(cli.files_and_names PROPERTIES PASS_REGULAR_EXPRESSION "\n0 failure\\(s\\)\n" TIMEOUT 600)
saferl_test(test_tensorboard test_tensorboard.cpp)
saferl_test(test_curves test_curves.cpp)
saferl_test(test_render test_render.cpp)
target_link_libraries(test_render PRIVATE saferl_render)
# a video of a trained run and of random actions, its frames counted by ffprobe
add_test(NAME cli.render_a_trained_policy COMMAND ${CMAKE_COMMAND} -E env bash -c
  "$<TARGET_FILE:saferl_cli> render --run '${CMAKE_CURRENT_BINARY_DIR}/cli-run' --episodes 2 --width 160 --height 120 --out '${CMAKE_CURRENT_BINARY_DIR}/cli-run.mp4' && ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height -of csv=p=0 '${CMAKE_CURRENT_BINARY_DIR}/cli-run.mp4'")
set_tests_properties(cli.render_a_trained_policy PROPERTIES DEPENDS cli.train_then_eval FIXTURES_REQUIRED cli_run
  PASS_REGULAR_EXPRESSION "wrote .*cli-run.mp4: 68 frames at 25 fps, 2 episode\\(s\\) of PointCircle \\(cpo, sampled actions\\).*\n160,120,68")
add_test(NAME cli.render_names_a_bad_video_name COMMAND saferl_cli render --env SafetyPointGoal1-v0
  --out ${CMAKE_CURRENT_BINARY_DIR}/x.avi)
set_tests_properties(cli.render_names_a_bad_video_name PROPERTIES PASS_REGULAR_EXPRESSION "must end in .mp4 or .gif")
saferl_test(test_export test_export.cpp)
target_compile_definitions(test_export PRIVATE SAFERL_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
saferl_test(test_sampler test_sampler.cpp)
saferl_test(test_parallel test_parallel.cpp)
add_test(NAME cli.train_rejects_unknown_key COMMAND saferl_cli train --set gama=0.9 --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(cli.train_rejects_unknown_key PROPERTIES PASS_REGULAR_EXPRESSION "unknown key 'gama'")
add_test(NAME cli.train_rejects_negative_limit COMMAND saferl_cli train --cost-limit -1 --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(cli.train_rejects_negative_limit PROPERTIES PASS_REGULAR_EXPRESSION "--cost-limit: cost_limit: every entry must be in \\[0, finite\\], got -1")
add_test(NAME cli.train_then_eval COMMAND ${CMAKE_COMMAND} -E env bash -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/cli-run' && $<TARGET_FILE:saferl_cli> train --iterations 2 --batch-size 2000 --quiet --out '${CMAKE_CURRENT_BINARY_DIR}/cli-run' && $<TARGET_FILE:saferl_cli> eval --run '${CMAKE_CURRENT_BINARY_DIR}/cli-run' --episodes 3 --deterministic")
# the trained run the render test draws (ctest -R render runs this first)
set_tests_properties(cli.train_then_eval PROPERTIES PASS_REGULAR_EXPRESSION "mean cost circle_boundary" FIXTURES_SETUP cli_run)
# two of a navigation task's named costs as two constraints: progress.csv has a column of each
add_test(NAME cli.train_against_named_costs COMMAND ${CMAKE_COMMAND} -E env bash -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/named-costs' && $<TARGET_FILE:saferl_cli> train --env SafetyPointButton1-v0 --iterations 1 --batch-size 2000 --quiet --set constraints=[hazards,gremlins] --set cost_limit=[10,5] --out '${CMAKE_CURRENT_BINARY_DIR}/named-costs' && head -1 '${CMAKE_CURRENT_BINARY_DIR}/named-costs/progress.csv'")
set_tests_properties(cli.train_against_named_costs PROPERTIES PASS_REGULAR_EXPRESSION "episode_cost_hazards,episode_cost_gremlins")
# a user's task from a plugin (examples/custom_task): trained, evaluated and swept by the CLI
add_library(dot_reach_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/custom_task/plugin.cpp)
target_link_libraries(dot_reach_plugin PRIVATE saferl::plugin)
add_test(NAME cli.plugin_task_trains_and_evaluates COMMAND ${CMAKE_COMMAND} -E env bash -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/plugin-run' && $<TARGET_FILE:saferl_cli> train --plugin $<TARGET_FILE:dot_reach_plugin> --env DotReach --iterations 2 --batch-size 2000 --cost-limit 2 --quiet --out '${CMAKE_CURRENT_BINARY_DIR}/plugin-run' && $<TARGET_FILE:saferl_cli> --plugin $<TARGET_FILE:dot_reach_plugin> eval --run '${CMAKE_CURRENT_BINARY_DIR}/plugin-run' --episodes 3")
set_tests_properties(cli.plugin_task_trains_and_evaluates PROPERTIES PASS_REGULAR_EXPRESSION "DotReach \\(cpo, iteration 2\\).*mean cost hazard")
add_test(NAME cli.plugin_that_does_not_load_is_named COMMAND saferl_cli train --plugin /nonexistent/libx.so --env DotReach
  --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(cli.plugin_that_does_not_load_is_named PROPERTIES PASS_REGULAR_EXPRESSION "plugin /nonexistent/libx.so does not load")
add_test(NAME cli.export_a_trained_policy COMMAND saferl_cli export --run ${CMAKE_CURRENT_BINARY_DIR}/cli-run
  --out ${CMAKE_CURRENT_BINARY_DIR}/cli-policy.hpp --namespace point_circle)
set_tests_properties(cli.export_a_trained_policy PROPERTIES DEPENDS cli.train_then_eval
  PASS_REGULAR_EXPRESSION "wrote .*cli-policy.hpp: the mean action of cpo on PointCircle \\(iteration 2\\), 9 -> 2")
# the command line's progress displays, compiled from its source
saferl_test(test_cli_progress test_cli_progress.cpp ${PROJECT_SOURCE_DIR}/apps/saferl/progress_bar.cpp)
target_include_directories(test_cli_progress PRIVATE ${PROJECT_SOURCE_DIR}/apps/saferl)
# a sweep's status lines where its output is not a terminal
add_test(NAME experiments.sweep_shows_each_runs_progress COMMAND ${CMAKE_COMMAND} -E env bash -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/status' && $<TARGET_FILE:saferl_cli> sweep '${PROJECT_SOURCE_DIR}/experiments/figure1-point-circle.yaml' --seeds 1 --jobs 1 --only cpo --out '${CMAKE_CURRENT_BINARY_DIR}/status' --set iterations=8 --set batch_size=4000 --status-every 0.5")
set_tests_properties(experiments.sweep_shows_each_runs_progress PROPERTIES
  PASS_REGULAR_EXPRESSION "cpo-seed0 +[0-9]/8 it  [0-9.]+ s/it  [0-9:]+ left\n  1 running, 0 queued, 0 finished, 0 failed; the sweep: [0-9:]+ left \\(estimate\\)")
# on a terminal (script gives the command one) a redrawn progress line in place of the log lines
find_program(SAFERL_SCRIPT script)
if(SAFERL_SCRIPT)
  add_test(NAME cli.progress_bar_on_a_terminal COMMAND ${SAFERL_SCRIPT} -qec
    "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/bar-run' && $<TARGET_FILE:saferl_cli> train --iterations 3 --batch-size 2000 --out '${CMAKE_CURRENT_BINARY_DIR}/bar-run'" /dev/null)
  set_tests_properties(cli.progress_bar_on_a_terminal PROPERTIES
    PASS_REGULAR_EXPRESSION "\\[============\\] 100% 6000 steps [^ ]+/s [0-9:]+ elapsed, 0:00 left  return [^ ]+  cost [^ ]+/5"
    FAIL_REGULAR_EXPRESSION "iter    1")
endif()
add_test(NAME cli.rollout_of_a_trained_policy COMMAND saferl_cli rollout --policy ${CMAKE_CURRENT_BINARY_DIR}/cli-run
  --episodes 2 --out ${CMAKE_CURRENT_BINARY_DIR}/trained.csv)
set_tests_properties(cli.rollout_of_a_trained_policy PROPERTIES DEPENDS cli.train_then_eval
  PASS_REGULAR_EXPRESSION "wrote 130 steps of 2 episode\\(s\\) of PointCircle")

# every experiment file parses and runs one (small) iteration of each of its runs
file(GLOB SAFERL_EXPERIMENTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/*.yaml)
foreach(experiment IN LISTS SAFERL_EXPERIMENTS)
  get_filename_component(stem ${experiment} NAME_WE)
  add_test(NAME experiments.${stem}_runs_one_iteration COMMAND ${CMAKE_COMMAND} -E env bash -c
    "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/smoke/${stem}' && $<TARGET_FILE:saferl_cli> sweep '${experiment}' --seeds 1 --jobs 1 --out '${CMAKE_CURRENT_BINARY_DIR}/smoke' --set iterations=1 --set batch_size=1000")
  set_tests_properties(experiments.${stem}_runs_one_iteration PROPERTIES
    PASS_REGULAR_EXPRESSION "finished" FAIL_REGULAR_EXPRESSION "FAILED")
endforeach()
# --only: the named runs and no others; a label the file lacks is named with the ones it has
add_test(NAME experiments.sweep_only_named_runs COMMAND ${CMAKE_COMMAND} -E env bash -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/only' && $<TARGET_FILE:saferl_cli> sweep '${PROJECT_SOURCE_DIR}/experiments/figure1-point-circle.yaml' --seeds 1 --jobs 1 --only trpo --out '${CMAKE_CURRENT_BINARY_DIR}/only' --set iterations=1 --set batch_size=1000 && ls -d '${CMAKE_CURRENT_BINARY_DIR}/only/figure1-point-circle'/*/")
set_tests_properties(experiments.sweep_only_named_runs PROPERTIES
  PASS_REGULAR_EXPRESSION "1 run\\(s\\) to do.*finished [^\n]*\n[^\n]*/trpo-seed0/\n$")
add_test(NAME experiments.sweep_only_rejects_unknown_label COMMAND saferl_cli sweep
  ${PROJECT_SOURCE_DIR}/experiments/figure1-point-circle.yaml --only cpo tpro --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(experiments.sweep_only_rejects_unknown_label PROPERTIES
  PASS_REGULAR_EXPRESSION "--only tpro: .* has no run of that name \\(its runs: cpo, pdo, trpo, pdo-nu1000\\)")
# the launcher's options: each misuse named, and a Ray driver that cannot start said so, before
# any training starts (the Ray cluster itself: tests/python/test_ray_sweep.py)
set(sweep_file ${PROJECT_SOURCE_DIR}/experiments/figure1-point-circle.yaml)
add_test(NAME experiments.sweep_launcher_unknown COMMAND saferl_cli sweep ${sweep_file} --launcher slurm --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(experiments.sweep_launcher_unknown PROPERTIES
  PASS_REGULAR_EXPRESSION "--launcher slurm: local \\(processes on this machine\\) or ray \\(a Ray cluster\\)")
add_test(NAME experiments.sweep_address_needs_ray COMMAND saferl_cli sweep ${sweep_file} --address 127.0.0.2:6379 --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(experiments.sweep_address_needs_ray PROPERTIES
  PASS_REGULAR_EXPRESSION "--address 127.0.0.2:6379 is a Ray cluster's: add --launcher ray")
add_test(NAME experiments.sweep_ray_has_no_jobs COMMAND saferl_cli sweep ${sweep_file} --launcher ray --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/never)
set_tests_properties(experiments.sweep_ray_has_no_jobs PROPERTIES
  PASS_REGULAR_EXPRESSION "--jobs is the local launcher's")
add_test(NAME experiments.sweep_ray_without_its_python COMMAND ${CMAKE_COMMAND} -E env SAFERL_PYTHON=/nonexistent/python3
  bash -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/no-driver' && ! $<TARGET_FILE:saferl_cli> sweep '${sweep_file}' --seeds 1 --launcher ray --out '${CMAKE_CURRENT_BINARY_DIR}/no-driver' && ls '${CMAKE_CURRENT_BINARY_DIR}/no-driver/figure1-point-circle'")
set_tests_properties(experiments.sweep_ray_without_its_python PROPERTIES
  PASS_REGULAR_EXPRESSION "cannot start the Ray driver /nonexistent/python3 -m saferl.ray_sweep: No such file or directory \\(SAFERL_PYTHON names [^\n]*\n\\s*ray-driver.log\n$")
add_test(NAME experiments.plot_learning_curves COMMAND saferl_cli plot
  ${CMAKE_CURRENT_BINARY_DIR}/smoke/figure1-point-circle/cpo-seed0 ${CMAKE_CURRENT_BINARY_DIR}/smoke/figure1-point-circle/trpo-seed0
  --title smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/curves.png)
set_tests_properties(experiments.plot_learning_curves PROPERTIES
  DEPENDS experiments.figure1-point-circle_runs_one_iteration PASS_REGULAR_EXPRESSION "wrote .*curves.png")
# the same as SVG, smoothed, with the std band; the file is an SVG document with both panels
add_test(NAME experiments.plot_svg_smoothed COMMAND ${CMAKE_COMMAND} -E env bash -c
  "$<TARGET_FILE:saferl_cli> plot '${CMAKE_CURRENT_BINARY_DIR}/smoke/figure1-point-circle/cpo-seed0' --band std --smooth 3 --out '${CMAKE_CURRENT_BINARY_DIR}/smoke/curves.svg' && grep -qF '<svg' '${CMAKE_CURRENT_BINARY_DIR}/smoke/curves.svg' && grep -qF 'average return' '${CMAKE_CURRENT_BINARY_DIR}/smoke/curves.svg' && grep -qF 'mean +- 1 std over seeds, moving average of 3 iterations' '${CMAKE_CURRENT_BINARY_DIR}/smoke/curves.svg' && echo 'an SVG of both panels' || echo 'not the SVG expected' '${CMAKE_CURRENT_BINARY_DIR}/smoke/curves.svg'")
set_tests_properties(experiments.plot_svg_smoothed PROPERTIES
  DEPENDS experiments.figure1-point-circle_runs_one_iteration PASS_REGULAR_EXPRESSION "wrote .*curves.svg\nan SVG of both panels")
add_test(NAME experiments.plot_names_a_bad_band COMMAND saferl_cli plot ${CMAKE_CURRENT_BINARY_DIR} --band sem
  --out ${CMAKE_CURRENT_BINARY_DIR}/never.png)
set_tests_properties(experiments.plot_names_a_bad_band PROPERTIES PASS_REGULAR_EXPRESSION "band 'sem': one of ci")
add_test(NAME experiments.plot_refuses_a_missing_run COMMAND saferl_cli plot ${CMAKE_CURRENT_BINARY_DIR}/no-such-run
  --out ${CMAKE_CURRENT_BINARY_DIR}/never.png)
set_tests_properties(experiments.plot_refuses_a_missing_run PROPERTIES PASS_REGULAR_EXPRESSION "no run directory .*no-such-run \\(nothing was written\\)")
add_test(NAME experiments.plot_trajectory COMMAND saferl_cli plot --trajectory ${CMAKE_CURRENT_BINARY_DIR}/trained.csv
  --env PointCircle --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/trajectory.png)
set_tests_properties(experiments.plot_trajectory PROPERTIES
  DEPENDS cli.rollout_of_a_trained_policy PASS_REGULAR_EXPRESSION "wrote .*trajectory.png")
# the geometry is the task's, named: without --env, or with an unknown one, nothing is drawn
add_test(NAME experiments.plot_trajectory_needs_its_env COMMAND saferl_cli plot --trajectory
  ${CMAKE_CURRENT_BINARY_DIR}/trained.csv --out ${CMAKE_CURRENT_BINARY_DIR}/never.png)
set_tests_properties(experiments.plot_trajectory_needs_its_env PROPERTIES
  PASS_REGULAR_EXPRESSION "plot --trajectory needs --env NAME")

# data-parallel training under MPI: 2 ranks, oversubscribed (CI machines may have fewer cores),
# allowed as root (CI containers run as root)
if(SAFERL_HAVE_MPI)
  add_executable(test_mpi test_mpi.cpp)
  target_link_libraries(test_mpi PRIVATE saferl_mpi GTest::gtest saferl_warnings)
  target_compile_definitions(test_mpi PRIVATE SAFERL_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  set(SAFERL_MPIRUN ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe)
  set(SAFERL_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
  add_test(NAME mpi.two_ranks COMMAND ${SAFERL_MPIRUN} $<TARGET_FILE:test_mpi>)
  set_tests_properties(mpi.two_ranks PROPERTIES ENVIRONMENT "${SAFERL_MPI_ENV}" TIMEOUT 300)
  # the command line under mpirun: train on an uneven batch, then resume
  add_test(NAME mpi.cli_train_and_resume COMMAND ${CMAKE_COMMAND} -E env ${SAFERL_MPI_ENV} bash -c
    "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/mpi-cli' && ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:saferl_cli> train --iterations 2 --batch-size 1001 --set envs=3 --out '${CMAKE_CURRENT_BINARY_DIR}/mpi-cli' && ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:saferl_cli> train --resume '${CMAKE_CURRENT_BINARY_DIR}/mpi-cli' --iterations 3")
  set_tests_properties(mpi.cli_train_and_resume PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "resuming .* at iteration 2 of 3 on 2 ranks.*iter +3 .*ranks 2 hash")
  # a bad key fails every rank with the error named, instead of hanging
  add_test(NAME mpi.cli_error_stops_every_rank COMMAND ${SAFERL_MPIRUN} $<TARGET_FILE:saferl_cli> train --set gama=1 --out '${CMAKE_CURRENT_BINARY_DIR}/mpi-never')
  set_tests_properties(mpi.cli_error_stops_every_rank PROPERTIES ENVIRONMENT "${SAFERL_MPI_ENV}" TIMEOUT 60
    PASS_REGULAR_EXPRESSION "unknown key 'gama'")
endif()

# nothing outside --out: an experiment name that is a path is refused before anything is touched
add_test(NAME cli.sweep_refuses_a_name_that_is_a_path COMMAND ${CMAKE_COMMAND} -E env bash -c
  "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/keep' && printf 'name: ../keep\\nenv: PointCircle\\nruns:\\n  cpo: {}\\n' > '${CMAKE_CURRENT_BINARY_DIR}/evil.yaml' && $<TARGET_FILE:saferl_cli> sweep '${CMAKE_CURRENT_BINARY_DIR}/evil.yaml' --out '${CMAKE_CURRENT_BINARY_DIR}/sweep-out'; test -d '${CMAKE_CURRENT_BINARY_DIR}/keep'")
set_tests_properties(cli.sweep_refuses_a_name_that_is_a_path PROPERTIES
  PASS_REGULAR_EXPRESSION "name '../keep' must be a single directory name")
# Ctrl-C finishes the iteration, writes a checkpoint and exits with 130; the run then evaluates
# and resumes
add_test(NAME cli.interrupt_stops_with_a_checkpoint COMMAND ${CMAKE_COMMAND} -E env bash -c
  "d='${CMAKE_CURRENT_BINARY_DIR}/interrupted'; rm -rf \"$d\"; $<TARGET_FILE:saferl_cli> train --iterations 100000 --batch-size 2000 --threads 1 --out \"$d\" & p=$!; sleep 2; kill -INT $p; wait $p; echo \"exit $?\"; $<TARGET_FILE:saferl_cli> eval --run \"$d\" --episodes 1 | head -1")
set_tests_properties(cli.interrupt_stops_with_a_checkpoint PROPERTIES
  PASS_REGULAR_EXPRESSION "stopped at iteration [0-9]+ of 100000 with a checkpoint[^\n]*\nexit 130\nPointCircle \\(cpo, iteration [0-9]+\\)")
# a finished run whose settings the experiment file (here: --set) no longer gives is not skipped
add_test(NAME experiments.sweep_refuses_changed_settings COMMAND ${CMAKE_COMMAND} -E env bash -c
  "d='${CMAKE_CURRENT_BINARY_DIR}/changed'; rm -rf \"$d\"; $<TARGET_FILE:saferl_cli> sweep '${PROJECT_SOURCE_DIR}/experiments/figure1-point-circle.yaml' --seeds 1 --jobs 1 --only trpo --out \"$d\" --set iterations=1 --set batch_size=1000 > /dev/null && $<TARGET_FILE:saferl_cli> sweep '${PROJECT_SOURCE_DIR}/experiments/figure1-point-circle.yaml' --seeds 1 --jobs 1 --only trpo --out \"$d\" --set iterations=1 --set batch_size=1200")
set_tests_properties(experiments.sweep_refuses_changed_settings PROPERTIES
  PASS_REGULAR_EXPRESSION "trpo-seed0 was trained with other settings than .* now gives \\(batch_size\\)")
target_compile_definitions(test_algos PRIVATE SAFERL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
