find_package(GTest REQUIRED)

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(TEST_SHADER_OUT ${CMAKE_CURRENT_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${TEST_SHADER_OUT})
# Test-only shaders (tests/shaders), embedded in the test executable alone, as the renderer's are.
set(TEST_SHADERS light_tree_probe loop_limit_probe)
set(TEST_SHADER_HEADERS)
foreach(name ${TEST_SHADERS})
  add_custom_command(
    OUTPUT ${TEST_SHADER_OUT}/${name}_comp.h
    COMMAND ${Vulkan_GLSLANG_VALIDATOR_EXECUTABLE} -V --target-env vulkan1.3 -I${SHADER_DIR}
            --vn shader_${name}_comp -o ${TEST_SHADER_OUT}/${name}_comp.h
            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${name}.comp
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${name}.comp ${SHADER_HEADERS}
    COMMENT "glslangValidator tests/shaders/${name}.comp"
    VERBATIM)
  list(APPEND TEST_SHADER_HEADERS ${TEST_SHADER_OUT}/${name}_comp.h)
endforeach()
add_executable(shadelab_tests ${TEST_SOURCES} ${TEST_SHADER_HEADERS})
target_include_directories(shadelab_tests PRIVATE ${TEST_SHADER_OUT})
target_link_libraries(shadelab_tests PRIVATE shadelab_core shadelab_viewer GTest::gtest_main PkgConfig::STB)
if(SHADELAB_SANITIZE)
  target_sources(shadelab_tests PRIVATE ${CMAKE_SOURCE_DIR}/src/sanitizer_options.cpp)
endif()
target_compile_options(shadelab_tests PRIVATE ${SHADELAB_WARNINGS})
target_compile_definitions(shadelab_tests PRIVATE SHADELAB_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
                                                  SHADELAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Mutated inputs per fuzz test (test_fuzz_inputs.cpp): a quick sample in the normal build, the full
# run where the sanitizers catch what a mutant breaks without crashing.
if(SHADELAB_SANITIZE)
  target_compile_definitions(shadelab_tests PRIVATE SHADELAB_FUZZ_CASES=3000)
else()
  target_compile_definitions(shadelab_tests PRIVATE SHADELAB_FUZZ_CASES=300)
endif()

# Every GPU test runs on lavapipe with the validation layer (and synchronization validation,
# enabled by the context) on; the tests fail on any validation error.
set(LAVAPIPE_ENV
    VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
    VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation)
# One ctest test per GoogleTest suite (tests/discover_suites.cmake says why), listed from the
# binary each time it links; until then a placeholder test fails saying so.
set(SUITES_FILE ${CMAKE_CURRENT_BINARY_DIR}/shadelab_tests_suites.cmake)
string(REPLACE ";" "|" LAVAPIPE_ENV_TEXT "${LAVAPIPE_ENV}")
add_custom_command(TARGET shadelab_tests POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -D TEST_EXECUTABLE=$<TARGET_FILE:shadelab_tests> -D CTEST_FILE=${SUITES_FILE}
                           -D WORKING_DIRECTORY=${CMAKE_CURRENT_BINARY_DIR} -D ENVIRONMENT=${LAVAPIPE_ENV_TEXT}
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/discover_suites.cmake
                   VERBATIM)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/shadelab_tests_include.cmake
     "if(EXISTS [==[${SUITES_FILE}]==])\n  include([==[${SUITES_FILE}]==])\nelse()\n  add_test(shadelab_tests_NOT_BUILT shadelab_tests_NOT_BUILT)\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/shadelab_tests_include.cmake)

# The command line, as a user runs it: bad input fails with one line and leaves no output folder.
add_test(NAME cli_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:shadelab> ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
add_test(NAME cli_render_default
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_render.sh $<TARGET_FILE:shadelab>)
# Kills, failed renames, a full disk and concurrent runs: --out is the old output or the new, whole.
add_test(NAME cli_output_faults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_faults.sh $<TARGET_FILE:shadelab>)
add_test(NAME cli_bench_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench.sh $<TARGET_FILE:shadelab>)
# How many point lights the area lights need: the study's files and refusals.
add_test(NAME cli_bench_area
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench_area.sh $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR})
# What the light count costs: the scale study's rows, slopes and refusals.
add_test(NAME cli_bench_scale
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench_scale.sh $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR})
# Lights that move: the last of N frames is the still render of its instant; the flag's refusals.
add_test(NAME cli_bench_animate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench_animate.sh $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR})
# The stress scenes (assets/stress/) run at their own lights, the tree within its bound.
add_test(NAME cli_bench_stress
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench_stress.sh $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR})
# A sweep in 3 shards merges to the table of the sweep in one; bad --shard and --merge input.
add_test(NAME cli_bench_shards
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench_shards.sh $<TARGET_FILE:shadelab>)
# Every planted bug of tools/mutants.txt still finds its original line, once: the mutation audit
# (tools/mutate.sh, not part of CI) keeps up with the code it mutates.
add_test(NAME mutants_apply
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/mutate.py check ${CMAKE_SOURCE_DIR}/tools/mutants.txt ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_bad_input cli_render_default cli_output_faults cli_bench_quick cli_bench_area cli_bench_scale
                     cli_bench_animate cli_bench_stress cli_bench_shards
                     PROPERTIES ENVIRONMENT "${LAVAPIPE_ENV}")

# The viewer in a real window: Xvfb at depth 24 (a surface needs it to have formats).
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  # The longest script by far, in two halves that run side by side (each every other check), each
  # under its own Xvfb.
  foreach(part 1 2)
    add_test(NAME cli_view_${part}
             COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
                     bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_view.sh $<TARGET_FILE:shadelab> ${CMAKE_SOURCE_DIR} ${part}/2)
  endforeach()
  # Under AddressSanitizer, freed memory waits in its quarantine (up to 256 MiB): the resident-memory
  # check of the resize loop is the normal build's.
  set(VIEW_ENV ${LAVAPIPE_ENV})
  if(SHADELAB_SANITIZE)
    list(APPEND VIEW_ENV SHADELAB_SANITIZED=1)
  endif()
  # Started first (ctest runs the costliest first), so that the rest of the suite runs beside them.
  set_tests_properties(cli_view_1 cli_view_2 PROPERTIES ENVIRONMENT "${VIEW_ENV}" COST 1000)
endif()
set_tests_properties(cli_bench_shards PROPERTIES COST 100)
