# libFuzzer targets (tools/fuzz.sh builds them with clang into build-fuzz/ and runs them), and in
# every build their replay drivers: each target's kept corpus, tests/fuzz/corpus/TARGET/, run as
# a CTest test through the target's LLVMFuzzerTestOneInput.
set(HELIX_FUZZ_TARGETS
  fuzz_robot_model fuzz_daemon_config fuzz_script fuzz_pa1_files fuzz_pose_point_files
  fuzz_batch_lines fuzz_request_validation fuzz_trajectory_csv)

function(helix_fuzz_target name)
  set(sources ${name}.cpp)
  set(libs helix::config helix::planners)
  # The script reader and the request validation need runtime/'s headers and script.cpp only,
  # not the whole controller library (its two explicit instantiations are the slowest files
  # to compile with the fuzzer's instrumentation).
  if(name STREQUAL "fuzz_script")
    list(APPEND sources ${PROJECT_SOURCE_DIR}/runtime/script/script.cpp)
  endif()
  if(name MATCHES "script|request_validation")
    set(extra_includes ${PROJECT_SOURCE_DIR}/runtime)
  elseif(name MATCHES "pa1|pose_point")
    set(libs helix::calibration)
  elseif(name STREQUAL "fuzz_robot_model")
    set(libs helix::model)
  elseif(name STREQUAL "fuzz_batch_lines")
    list(APPEND sources ${PROJECT_SOURCE_DIR}/tools/helix/cli_common.cpp)
  endif()
  foreach(kind IN ITEMS fuzzer replay)
    if(kind STREQUAL "fuzzer" AND NOT HELIX_FUZZ)
      continue()
    endif()
    set(target ${name})
    if(kind STREQUAL "replay")
      set(target ${name}_replay)
      add_executable(${target} ${sources} replay_main.cpp)
    else()
      add_executable(${target} ${sources})
      target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    endif()
    target_link_libraries(${target} PRIVATE ${libs} CLI11::CLI11)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools/helix
                               ${extra_includes})
    target_compile_definitions(${target} PRIVATE
      HELIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      HELIX_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/panda.yaml")
  endforeach()
  if(NOT HELIX_FUZZ AND HELIX_BUILD_TESTS)
    add_test(NAME FuzzCorpus.${name} COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
endfunction()

foreach(t IN LISTS HELIX_FUZZ_TARGETS)
  helix_fuzz_target(${t})
endforeach()
