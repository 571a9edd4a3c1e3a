# libFuzzer targets (clang): the config parser, the checkpoint reader, the experiment-file reader,
# the TensorBoard event reader.
# Configure with clang and -DSAFERL_FUZZ=ON (scripts/fuzz.sh does), which builds the library with
# fuzzer coverage and the sanitizers; the seed corpora are in fuzz/corpus.
foreach(target fuzz_config fuzz_checkpoint fuzz_experiment fuzz_tensorboard)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE saferl)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
