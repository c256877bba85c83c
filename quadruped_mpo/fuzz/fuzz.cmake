# quadruped_mpo's fuzz targets: fuzz_checkpoint (learner and agent checkpoints, replay blobs),
# fuzz_agent_steps (environment steps into the agent, transitions into the adder and the replay) and
# fuzz_policy_file (the policy file's reader, in the experiment library).
# With -DQUADRUPED_FUZZ=ON (clang, see launch_scripts/scripts/fuzz.sh) libFuzzer binaries and the
# checkpoint seed writer; always, one gtest per target replaying its corpus.
# The libFuzzer binaries are development tools of a source checkout (fuzz.sh), never installed.
#catkin_lint: ignore uninstalled_target
# The fuzz helpers (src/quadruped_common/fuzz: input reader, corpus replay) are no package's
# public headers: the fuzz targets and corpus tests of this repository include them by path (a
# source checkout of the whole repository, where every fuzz target and corpus test is built).
#catkin_lint: ignore external_directory
set(QUADRUPED_FUZZ_HELPERS ${CMAKE_CURRENT_SOURCE_DIR}/../src/quadruped_common/fuzz)
option(QUADRUPED_FUZZ "Build the libFuzzer targets (needs clang; launch_scripts/scripts/fuzz.sh)" OFF)
foreach(_fuzz_target fuzz_checkpoint fuzz_agent_steps fuzz_policy_file)
  set(_fuzz_library quadruped_mpo_agent)
  if(_fuzz_target STREQUAL fuzz_policy_file)
    set(_fuzz_library quadruped_mpo_experiment)
  endif()
  file(GLOB _fuzz_seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${_fuzz_target}/*)
  list(LENGTH _fuzz_seeds _fuzz_seed_count)
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(test_${_fuzz_target}_corpus test/test_${_fuzz_target}_corpus.cpp fuzz/${_fuzz_target}.cpp)
    target_include_directories(test_${_fuzz_target}_corpus PRIVATE ${QUADRUPED_FUZZ_HELPERS} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
    target_link_libraries(test_${_fuzz_target}_corpus ${_fuzz_library} ${GTEST_MAIN_LIBRARIES})
    target_compile_definitions(test_${_fuzz_target}_corpus PRIVATE
      FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${_fuzz_target}"
      FUZZ_CORPUS_MIN_FILES=${_fuzz_seed_count})
  endif()
  if(QUADRUPED_FUZZ)
    add_executable(${_fuzz_target} fuzz/${_fuzz_target}.cpp)
    target_compile_options(${_fuzz_target} PRIVATE -fsanitize=fuzzer)
    target_include_directories(${_fuzz_target} PRIVATE ${QUADRUPED_FUZZ_HELPERS})
    # libFuzzer supplies main() (a link flag; target_link_options needs CMake 3.13).
    target_link_libraries(${_fuzz_target} -fsanitize=fuzzer)
    target_link_libraries(${_fuzz_target} ${_fuzz_library})
  endif()
endforeach()
if(QUADRUPED_FUZZ)
  add_executable(make_checkpoint_seeds fuzz/make_checkpoint_seeds.cpp)
  target_link_libraries(make_checkpoint_seeds quadruped_mpo_agent)
  target_include_directories(make_checkpoint_seeds PRIVATE ${QUADRUPED_FUZZ_HELPERS})
endif()
