# Fuzz targets (libFuzzer, with AddressSanitizer and UndefinedBehaviorSanitizer):
# built in their own tree by tools/fuzz.sh (clang, -DSWARM_FUZZ=ON), which
# instruments every library of the project. Seeds: tests/fuzz/corpus/<target>/
# (fuzz_samples': written by fuzz_seeds).
foreach(target fuzz_scenario fuzz_runlog fuzz_csv)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE swarm_engine -fsanitize=fuzzer)
  swarm_warnings(${target})
endforeach()
if(SWARM_BUILD_DDS)
  add_executable(fuzz_samples fuzz_samples.cc)
  target_link_libraries(fuzz_samples PRIVATE swarm_runtime swarm_step_assembler swarm_command_gate swarm_row_assembler
                        -fsanitize=fuzzer)
  swarm_warnings(fuzz_samples)
  add_executable(fuzz_seeds fuzz_seeds.cc)
  target_link_libraries(fuzz_seeds PRIVATE swarm_dds_types)
  target_include_directories(fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
  swarm_warnings(fuzz_seeds)
endif()
