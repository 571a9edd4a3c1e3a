# libFuzzer targets (clang): the config parser, the checkpoint reader, the experiment-file reader,
# the TensorBoard event reader, the command line (through the CLI's definitions), a run
# directory's files read on resume.
# Configure with clang and -DSAFERL_FUZZ=ON (scripts/fuzz.sh does), which builds the library with
# fuzzer coverage and the sanitizers; the seed corpora are in fuzz/corpus.
foreach(target fuzz_config fuzz_checkpoint fuzz_experiment fuzz_tensorboard fuzz_run_files)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE saferl)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_argv fuzz_argv.cpp)
target_include_directories(fuzz_argv PRIVATE ${PROJECT_SOURCE_DIR}/apps/saferl)
target_link_libraries(fuzz_argv PRIVATE saferl_cli_commands)
target_link_options(fuzz_argv PRIVATE -fsanitize=fuzzer)
