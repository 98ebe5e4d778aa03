# Fuzz harnesses of the readers of user files (docs/hostile_input.md). Each is one
# LLVMFuzzerTestOneInput, built two ways:
#  - replay_NAME (with HEART_TESTS): the harness with replay_main.cpp, any compiler; CTest
#    feeds it corpus/NAME (the seeds) and crashes/NAME (the minimised inputs of every crash
#    found, kept as regression tests), in the normal and in the sanitizer build;
#  - fuzz_NAME (with HEART_FUZZ, Clang): the libFuzzer binary scripts/fuzz.sh runs.
# The io harnesses need only heart_io (label "io": the sanitizer build in CI runs them);
# stage_inputs needs the stages' readers in heart.
if(HEART_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HEART_FUZZ needs Clang (libFuzzer): CXX=clang++ (scripts/fuzz.sh)")
endif()

function(heart_harness name library label)
  set(here ${CMAKE_CURRENT_SOURCE_DIR})
  if(HEART_TESTS)
    add_executable(replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(replay_${name} PRIVATE ${library})
    target_include_directories(replay_${name} PRIVATE ${here})
    set(inputs ${here}/corpus/${name})
    if(EXISTS ${here}/crashes/${name})
      list(APPEND inputs ${here}/crashes/${name})
    endif()
    add_test(NAME fuzz.${name} COMMAND replay_${name} ${inputs})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS "${label}" TIMEOUT 300)
  endif()
  if(HEART_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${library})
    target_include_directories(fuzz_${name} PRIVATE ${here})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

foreach(name csv parameters vtu vtp vtk_legacy pvd metaimage nifti gmsh)
  heart_harness(${name} heart_io io)
endforeach()
heart_harness(stage_inputs heart stages)
