# The URDF-to-mirror fuzz target (fuzz_urdf_mirror.cpp): with -DQUADRUPED_FUZZ=ON (clang, see
# launch_scripts/scripts/fuzz.sh) a libFuzzer binary; always, a gtest replaying its corpus.
# The libFuzzer binaries are development tools of a source checkout (fuzz.sh), never installed.
#catkin_lint: ignore uninstalled_target
# The fuzz helpers (src/quadruped_common/fuzz: input reader, corpus replay) are no package's
# public headers: the fuzz targets and corpus tests of this repository include them by path (a
# source checkout of the whole repository, where every fuzz target and corpus test is built).
#catkin_lint: ignore external_directory
set(QUADRUPED_FUZZ_HELPERS ${CMAKE_CURRENT_SOURCE_DIR}/../src/quadruped_common/fuzz)
option(QUADRUPED_FUZZ "Build the libFuzzer targets (needs clang; launch_scripts/scripts/fuzz.sh)" OFF)
file(GLOB _fuzz_urdf_seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/fuzz_urdf_mirror/*)
list(LENGTH _fuzz_urdf_seeds _fuzz_urdf_seed_count)
# The URDF fixtures seed the corpus where they lie (fuzz.sh passes their folders to libFuzzer).
file(GLOB _fuzz_urdf_fixtures CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/fixtures/*.urdf)
list(LENGTH _fuzz_urdf_fixtures _fuzz_urdf_fixture_count)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_fuzz_urdf_mirror_corpus test/test_fuzz_urdf_mirror_corpus.cpp fuzz/fuzz_urdf_mirror.cpp)
  target_include_directories(test_fuzz_urdf_mirror_corpus PRIVATE ${QUADRUPED_FUZZ_HELPERS} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  target_link_libraries(test_fuzz_urdf_mirror_corpus quadruped_move_mirror ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_fuzz_urdf_mirror_corpus PRIVATE
    FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/fuzz_urdf_mirror"
    FUZZ_CORPUS_MIN_FILES=${_fuzz_urdf_seed_count}
    FUZZ_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/fixtures"
    FUZZ_FIXTURE_MIN_FILES=${_fuzz_urdf_fixture_count}
    FUZZ_ROBOT_URDF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../quadruped_sim/urdf")
endif()
if(QUADRUPED_FUZZ)
  add_executable(fuzz_urdf_mirror fuzz/fuzz_urdf_mirror.cpp)
  target_compile_options(fuzz_urdf_mirror PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_urdf_mirror PRIVATE ${QUADRUPED_FUZZ_HELPERS})
  # libFuzzer supplies main() (a link flag; target_link_options needs CMake 3.13).
  target_link_libraries(fuzz_urdf_mirror -fsanitize=fuzzer)
  target_link_libraries(fuzz_urdf_mirror quadruped_move_mirror)
endif()
