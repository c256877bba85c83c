# The sim's input fuzz target (fuzz_sim_inputs.cpp: action gate, MoveEnv::step/setState): with
# -DQUADRUPED_FUZZ=ON (clang, see launch_scripts/scripts/fuzz.sh) a libFuzzer binary; always, a
# gtest replaying its corpus.
# The libFuzzer binaries are development tools of a source checkout (fuzz.sh), never installed.
#catkin_lint: ignore uninstalled_target
# The fuzz helpers (src/quadruped_common/fuzz: input reader, corpus replay) are no package's
# public headers: the fuzz targets and corpus tests of this repository include them by path (a
# source checkout of the whole repository, where every fuzz target and corpus test is built).
#catkin_lint: ignore external_directory
set(QUADRUPED_FUZZ_HELPERS ${CMAKE_CURRENT_SOURCE_DIR}/../src/quadruped_common/fuzz)
option(QUADRUPED_FUZZ "Build the libFuzzer targets (needs clang; launch_scripts/scripts/fuzz.sh)" OFF)
file(GLOB _fuzz_sim_seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/fuzz_sim_inputs/*)
list(LENGTH _fuzz_sim_seeds _fuzz_sim_seed_count)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_fuzz_sim_inputs_corpus test/test_fuzz_sim_inputs_corpus.cpp fuzz/fuzz_sim_inputs.cpp)
  target_include_directories(test_fuzz_sim_inputs_corpus PRIVATE ${QUADRUPED_FUZZ_HELPERS} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  target_link_libraries(test_fuzz_sim_inputs_corpus quadruped_move_env quadruped_sim_node_logic ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_fuzz_sim_inputs_corpus PRIVATE
    FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/fuzz_sim_inputs"
    FUZZ_CORPUS_MIN_FILES=${_fuzz_sim_seed_count})
endif()
if(QUADRUPED_FUZZ)
  add_executable(fuzz_sim_inputs fuzz/fuzz_sim_inputs.cpp)
  target_compile_options(fuzz_sim_inputs PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_sim_inputs PRIVATE ${QUADRUPED_FUZZ_HELPERS})
  # libFuzzer supplies main() (a link flag; target_link_options needs CMake 3.13).
  target_link_libraries(fuzz_sim_inputs -fsanitize=fuzzer)
  target_link_libraries(fuzz_sim_inputs quadruped_move_env quadruped_sim_node_logic)
endif()
