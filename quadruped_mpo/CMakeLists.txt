cmake_minimum_required(VERSION 3.10)
project(quadruped_mpo)

# roscpp and quadruped_msgs only for the learner node (nodes/); the libraries stay ROS-free and
# neither is exported.
find_package(catkin REQUIRED COMPONENTS quadruped_common quadruped_symmetry quadruped_sim roscpp rosbag std_msgs quadruped_msgs topic_tools)
find_package(Eigen3 REQUIRED)
# yaml-cpp (Debian libyaml-cpp-dev): the presets and --config files (config_file.h).
find_package(yaml-cpp REQUIRED)
# Eigen spreads its matrix products over threads through OpenMP (Eigen::setNbThreads).
find_package(OpenMP)

# Portable by default (x86-64 baseline: SSE2 products). The learner's matrix products run about 3x
# faster with this CPU's AVX2/AVX-512: configure the whole workspace with
# -DCMAKE_CXX_FLAGS=-march=native. Whole workspace, not this package alone: Eigen's memory alignment
# (16 bytes with SSE2, 64 with AVX-512) must agree in every library that passes Eigen objects along.
if(NOT CMAKE_CXX_FLAGS MATCHES "-march=")
  message(STATUS "quadruped_mpo: portable build; -DCMAKE_CXX_FLAGS=-march=native makes the learner ~3x faster")
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES quadruped_mpo_core quadruped_mpo_agent quadruped_mpo_experiment
  CATKIN_DEPENDS quadruped_common quadruped_symmetry quadruped_sim
  DEPENDS EIGEN3
)

# ROS-free library: networks, losses, learner, checkpoints, replay buffer. Sources are listed
# explicitly (ROS nodes of this package must not land in it).
set(quadruped_mpo_core_sources
    src/core/mpo_config.cpp
    src/core/mpo_fields.cpp
    src/core/mlp.cpp
    src/core/gaussian_policy.cpp
    src/core/critic.cpp
    src/core/categorical_critic.cpp
    src/core/observation_normalizer.cpp
    src/core/adam.cpp
    src/core/network_reset.cpp
    src/core/random_normal.cpp
    src/core/exploration_noise.cpp
    src/core/mpo_losses.cpp
    src/core/mirror_augmentation.cpp
    src/core/mirror_loss.cpp
    src/core/equivariant_networks.cpp
    src/core/mpo_learner.cpp
    src/core/learner_checkpoint.cpp
    src/core/replay_buffer.cpp
    src/core/sum_tree.cpp
    src/core/n_step_adder.cpp
    src/core/product_precision.cpp
    src/core/openblas_sgemm.cpp
    )

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

add_library(quadruped_mpo_core ${quadruped_mpo_core_sources})
# Only the mirror library of quadruped_symmetry: its move mirror would bring in the simulator.
target_link_libraries(quadruped_mpo_core PUBLIC quadruped_common quadruped_mirror)
target_compile_features(quadruped_mpo_core PUBLIC cxx_std_17)
if(OpenMP_CXX_FOUND)
  target_link_libraries(quadruped_mpo_core PUBLIC OpenMP::OpenMP_CXX)
endif()
# OpenBLAS (Debian: libopenblas0-pthread), optional and loaded at run time (openblas_sgemm.h):
# the large products of --matmul-precision float32_mixed.
target_link_libraries(quadruped_mpo_core PRIVATE ${CMAKE_DL_LIBS})
# oneDNN (Debian: libdnnl-dev), optional: the bfloat16 matrix products behind --matmul-precision
# (product_precision.h). Found by its header and library, not its CMake config, which would
# require the OpenCL headers of its GPU runtime. Without it bfloat16 is refused by name.
find_path(DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.hpp)
find_library(DNNL_LIBRARY dnnl)
if(DNNL_INCLUDE_DIR AND DNNL_LIBRARY)
  target_include_directories(quadruped_mpo_core PRIVATE ${DNNL_INCLUDE_DIR})
  target_link_libraries(quadruped_mpo_core PRIVATE ${DNNL_LIBRARY})
  target_compile_definitions(quadruped_mpo_core PRIVATE QUADRUPED_HAVE_ONEDNN)
else()
  message(STATUS "quadruped_mpo: oneDNN not found (libdnnl-dev): no bfloat16 matrix products")
endif()

# Gradient steps per second of the learner at the reference sizes (a program, not a test).
add_executable(bench_mpo_step bench/bench_mpo_step.cpp)
target_link_libraries(bench_mpo_step quadruped_mpo_core)
install(TARGETS bench_mpo_step RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The GEMM ceiling of one step: its products alone, through Eigen, oneDNN's and OpenBLAS's sgemm.
add_executable(bench_gemm_ceiling bench/bench_gemm_ceiling.cpp)
target_link_libraries(bench_gemm_ceiling quadruped_mpo_core)
if(DNNL_INCLUDE_DIR AND DNNL_LIBRARY)
  target_include_directories(bench_gemm_ceiling PRIVATE ${DNNL_INCLUDE_DIR})
  target_link_libraries(bench_gemm_ceiling ${DNNL_LIBRARY})
  target_compile_definitions(bench_gemm_ceiling PRIVATE QUADRUPED_HAVE_ONEDNN)
endif()
install(TARGETS bench_gemm_ceiling RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Replay throughput at the reference sizes: adds, sampled batches, checkpoint blobs (a program, not a test).
add_executable(bench_replay_buffer bench/bench_replay_buffer.cpp)
target_link_libraries(bench_replay_buffer quadruped_mpo_core)
install(TARGETS bench_replay_buffer RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS quadruped_mpo_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # One gtest binary per test file, each linked against the core library.
  foreach(test_name
      test_layers
      test_mpo_losses
      test_mpo_learner
      test_mirror_augmentation
      test_symmetry_conditions
      test_checkpoint
      test_replay_buffer
      test_observation_normalizer
      test_n_step_adder
      test_network_reset
      test_categorical_critic
      )
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} quadruped_mpo_core ${GTEST_MAIN_LIBRARIES})
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# The actor/learner loop and the in-process runner (train_move, run_study.py, plot_study.py).
# ---------------------------------------------------------------------------------------------
# ROS-free and MuJoCo-free: learner + replay + n-step adder + schedule, fed environment steps; the
# in-process runner and the ROS learner node both drive it.
# The run shell around it (training_run.h) serves all three drivers: train_move, the learner
# node, train_from_bag. The episode seeds come from quadruped_common, as the sim's do.
add_library(quadruped_mpo_agent
  src/agent/agent_config.cpp
  src/agent/agent_fields.cpp
  src/agent/presets.cpp
  src/agent/config_file.cpp
  src/agent/settings_file.cpp
  src/agent/training_statistics.cpp
  src/agent/actor.cpp
  src/agent/update_schedule.cpp
  src/agent/evaluation_schedule.cpp
  src/agent/statistics_log.cpp
  src/agent/agent.cpp
  src/agent/agent_checkpoint.cpp
  src/agent/checkpoint_config.cpp
  src/agent/training_run.cpp
  src/agent/learner_thread.cpp
  src/agent/update_pipeline.cpp
)
target_link_libraries(quadruped_mpo_agent PUBLIC quadruped_mpo_core PRIVATE ${YAML_CPP_LIBRARIES})
target_include_directories(quadruped_mpo_agent PRIVATE ${YAML_CPP_INCLUDE_DIR})
# The presets are the launch package's YAML files (config_file.h): installed beside its launch files,
# or read from the source tree.
target_compile_definitions(quadruped_mpo_agent PRIVATE
  QUADRUPED_PRESET_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/share/quadruped_launch/config"
  QUADRUPED_PRESET_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../launch_scripts/config")

# One training run on the Move environment in-process (links MuJoCo through quadruped_move_env);
# episode seeds come from the sim node's sequence (quadruped_sim_node_logic, ROS-free) so that a
# run over ROS sees the same episodes.
add_library(quadruped_mpo_experiment src/experiment/experiment.cpp src/experiment/experiment_arguments.cpp
  src/experiment/run_settings.cpp
  src/experiment/policy_evaluation.cpp src/experiment/policy_file.cpp)
target_link_libraries(quadruped_mpo_experiment PUBLIC
  quadruped_mpo_agent quadruped_move_env quadruped_move_mirror quadruped_sim_node_logic)

add_executable(train_move apps/train_move.cpp)
target_link_libraries(train_move quadruped_mpo_experiment)
# Mirror error and torque symmetry indices of a trained policy's gait (a run directory's checkpoint).
add_executable(gait_symmetry apps/gait_symmetry.cpp)
target_link_libraries(gait_symmetry quadruped_mpo_experiment)
# A trained policy's return, righting rate, mirror error and gait symmetry on the fixed evaluation set.
add_executable(evaluate apps/evaluate.cpp)
target_link_libraries(evaluate quadruped_mpo_experiment)
# A run's policy alone, as a small file a robot can load (policy_file.h).
add_executable(export_policy apps/export_policy.cpp)
target_link_libraries(export_policy quadruped_mpo_experiment)

install(TARGETS quadruped_mpo_agent quadruped_mpo_experiment
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS train_move gait_symmetry evaluate export_policy RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# Gradient steps/s and env steps/s of the training loop per batch and condition (a program, not a test).
add_executable(bench_checkpoint_memory bench/bench_checkpoint_memory.cpp)
target_link_libraries(bench_checkpoint_memory quadruped_mpo_agent)
install(TARGETS bench_checkpoint_memory RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
add_executable(bench_agent_loop bench/bench_agent_loop.cpp)
target_link_libraries(bench_agent_loop quadruped_mpo_experiment)
install(TARGETS bench_agent_loop RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The grid of runs (train_move in parallel processes) and the figures (Debian's matplotlib).
catkin_install_python(PROGRAMS scripts/run_study.py scripts/plot_study.py scripts/gait_study.py scripts/plot_runs.py
  scripts/paired_study.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The agent's schedule, evaluation episodes, determinism and checkpoints (tiny networks).
  catkin_add_gtest(test_agent test/test_agent.cpp)
  target_link_libraries(test_agent quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  # The action repeat: held actions, one transition per action, evaluation and checkpoints alike.
  catkin_add_gtest(test_action_repeat test/test_action_repeat.cpp)
  target_link_libraries(test_action_repeat quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  # Prioritised replay: the sum tree, draws and weights, restored draws, the agent's priorities.
  catkin_add_gtest(test_prioritized_replay test/test_prioritized_replay.cpp)
  target_link_libraries(test_prioritized_replay quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  # The pipelined schedule: its worker thread, lockstep's updates on it, determinism, checkpoints.
  catkin_add_gtest(test_update_pipeline test/test_update_pipeline.cpp)
  target_link_libraries(test_update_pipeline quadruped_mpo_experiment ${GTEST_MAIN_LIBRARIES})
  # Agent's parts alone: the update and evaluation schedules, one actor's episode.
  catkin_add_gtest(test_agent_parts test/test_agent_parts.cpp)
  target_link_libraries(test_agent_parts quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  # Settings as YAML: the presets' files, a user's --config, refusals by file and key.
  catkin_add_gtest(test_config_file test/test_config_file.cpp)
  target_link_libraries(test_config_file quadruped_mpo_experiment ${GTEST_MAIN_LIBRARIES})
  # A checkpoint's settings rebuilt from the file: resumes whatever today's defaults are; a
  # checkpoint written by this code is committed in test/fixtures and must keep loading.
  catkin_add_gtest(test_checkpoint_config test/test_checkpoint_config.cpp)
  target_link_libraries(test_checkpoint_config quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_checkpoint_config PRIVATE FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/fixtures")
  # The run shell of every driver (files, resume, cadence, done marker, progress line).
  catkin_add_gtest(test_training_run test/test_training_run.cpp)
  target_link_libraries(test_training_run quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  # The hyper-parameter table: describe(), train_move's options, a run's saved arguments.
  catkin_add_gtest(test_agent_fields test/test_agent_fields.cpp)
  target_link_libraries(test_agent_fields quadruped_mpo_experiment ${GTEST_MAIN_LIBRARIES})
  # The bfloat16 matrix products: the switch, its refusals, agreement with float32 (train_move's
  # --matmul-precision too, hence the experiment library).
  catkin_add_gtest(test_product_precision test/test_product_precision.cpp)
  target_link_libraries(test_product_precision quadruped_mpo_experiment ${GTEST_MAIN_LIBRARIES})
  # The learner's config and the named presets (presets.cpp lives beside AgentConfig).
  catkin_add_gtest(test_mpo_config test/test_mpo_config.cpp)
  target_link_libraries(test_mpo_config quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  # The agent on the real Move environment: its upright index, a diverged episode's transitions.
  catkin_add_gtest(test_agent_on_move_env test/test_agent_on_move_env.cpp)
  target_link_libraries(test_agent_on_move_env quadruped_mpo_experiment ${GTEST_MAIN_LIBRARIES})
  # The policy file: export, read back, refusals, the numpy reader against the C++ policy.
  catkin_add_gtest(test_policy_file test/test_policy_file.cpp)
  target_link_libraries(test_policy_file quadruped_mpo_experiment ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_policy_file PRIVATE QUADRUPED_MPO_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}/scripts"
    QUADRUPED_MPO_PYTHON="${PYTHON_EXECUTABLE}")
  # The small study end to end through the programs (grid, CSVs, figures, resume); about 30 s.
  catkin_add_gtest(test_study_end_to_end test/test_study_end_to_end.cpp TIMEOUT 300)
  target_link_libraries(test_study_end_to_end quadruped_mpo_agent ${GTEST_MAIN_LIBRARIES})
  add_dependencies(test_study_end_to_end train_move gait_symmetry export_policy)
  target_compile_definitions(test_study_end_to_end PRIVATE
    QUADRUPED_MPO_TRAIN_MOVE="$<TARGET_FILE:train_move>"
    QUADRUPED_MPO_GAIT_SYMMETRY="$<TARGET_FILE:gait_symmetry>"
    QUADRUPED_MPO_EXPORT_POLICY="$<TARGET_FILE:export_policy>"
    QUADRUPED_MPO_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}/scripts"
    QUADRUPED_MPO_PYTHON="${PYTHON_EXECUTABLE}")
endif()

# ---------------------------------------------------------------------------------------------
# The ROS learner node (nodes/): the Agent behind the sims' step topics. Its ROS-free decisions
# (which steps to feed, the mirror map's checks) have a plain gtest.
# ---------------------------------------------------------------------------------------------
add_library(quadruped_mpo_node_logic STATIC
  nodes/step_stream.cpp
  nodes/sim_watch.cpp
  nodes/applied_action.cpp
  nodes/parameter_errors.cpp
  nodes/mirror_from_message.cpp
  nodes/statistics_message.cpp
)
target_include_directories(quadruped_mpo_node_logic PUBLIC nodes)
target_link_libraries(quadruped_mpo_node_logic PUBLIC quadruped_mpo_core)
add_dependencies(quadruped_mpo_node_logic ${catkin_EXPORTED_TARGETS})

# The node links the agent and its run shell only: neither MuJoCo nor the simulator.
add_executable(learner_node nodes/learner_node.cpp nodes/learner_params.cpp nodes/sim_channel.cpp nodes/graph_waits.cpp
  nodes/bag_recorder.cpp)
target_link_libraries(learner_node quadruped_mpo_node_logic quadruped_mpo_agent ${catkin_LIBRARIES})
add_dependencies(learner_node ${catkin_EXPORTED_TARGETS})
install(TARGETS learner_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The mean policy of a run's checkpoint on the sim (play.launch); reads the run, writes nothing.
add_executable(policy_player nodes/policy_player.cpp nodes/sim_channel.cpp nodes/graph_waits.cpp)
target_link_libraries(policy_player quadruped_mpo_node_logic quadruped_mpo_experiment quadruped_param_reader ${catkin_LIBRARIES})
add_dependencies(policy_player ${catkin_EXPORTED_TARGETS})
install(TARGETS policy_player RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Offline training from a recorded bag: the node's step filter over rosbag's reader, no master.
add_library(quadruped_mpo_bag_feed STATIC nodes/bag_feed.cpp nodes/bag_recorder.cpp)
target_link_libraries(quadruped_mpo_bag_feed PUBLIC quadruped_mpo_node_logic quadruped_mpo_agent ${catkin_LIBRARIES})
add_dependencies(quadruped_mpo_bag_feed ${catkin_EXPORTED_TARGETS})
add_executable(train_from_bag nodes/train_from_bag.cpp)
target_link_libraries(train_from_bag quadruped_mpo_bag_feed quadruped_mpo_experiment quadruped_move_mirror)
install(TARGETS train_from_bag RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_learner_node_logic test/test_learner_node_logic.cpp)
  target_link_libraries(test_learner_node_logic quadruped_mpo_node_logic quadruped_mpo_agent quadruped_move_mirror ${GTEST_MAIN_LIBRARIES})
endif()

# libFuzzer targets (-DQUADRUPED_FUZZ=ON, launch_scripts/scripts/fuzz.sh) and the gtest replaying their corpus.
include(fuzz/fuzz.cmake)

# ---------------------------------------------------------------------------------------------
# The study on a real Slurm: run_study.py --backend slurm against a one-node cluster
# that the test starts itself (munged, slurmctld, slurmd on private ports; skipped, saying why,
# where the Slurm packages are missing); the local and Slurm curves equal, a cancelled task
# resumed. About 50 s. Links no library of this package: it drives the programs.
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_study_slurm test/test_study_slurm.cpp TIMEOUT 300)
  target_link_libraries(test_study_slurm ${GTEST_MAIN_LIBRARIES})
  add_dependencies(test_study_slurm train_move)
  target_compile_definitions(test_study_slurm PRIVATE
    QUADRUPED_MPO_TRAIN_MOVE="$<TARGET_FILE:train_move>"
    QUADRUPED_MPO_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}/scripts"
    QUADRUPED_MPO_PYTHON="${PYTHON_EXECUTABLE}")
endif()
