cmake_minimum_required(VERSION 3.25)
project(shadelab LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer for every target (tools/test.sh builds build-asan with
# it). UB aborts instead of printing and going on, so a test fails on it. Only our code is
# instrumented: the Vulkan loader, lavapipe and the validation layer are not, but ASan's malloc
# still covers what they allocate.
option(SHADELAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SHADELAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Unity build: each target's sources compiled in batches, each batch as one file. Most of a file's
# compile time here is nlohmann::json's and GLM's templates instantiated again in each file; a
# batch instantiates them once (build/ from scratch on 2 cores: 155-186 s -> 90 s). Names local to
# a file must then differ from other files' (a clash is a compile error, in every build). Off in
# tools/mutate.sh's tree, which rebuilds one file per mutant.
option(SHADELAB_UNITY_BUILD "Compile each target's sources in batches (faster full builds)" ON)
set(CMAKE_UNITY_BUILD ${SHADELAB_UNITY_BUILD})

# Every dependency comes from Debian 12 packages (tools/setup.sh installs them).
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# --- Shaders: compiled at build time, embedded as C arrays (no .spv is committed or loaded) ---
set(SHADER_DIR ${CMAKE_SOURCE_DIR}/shaders)
set(SHADER_HEADERS ${SHADER_DIR}/shared.h ${SHADER_DIR}/phong.glsl ${SHADER_DIR}/light_tree.glsl
                   ${SHADER_DIR}/gbuffer_surface.glsl)  # included by the stages below
set(SHADER_OUT ${CMAKE_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${SHADER_OUT})
set(EMBEDDED_SHADERS)
# shader_<name>(<stage file> [defines...]): one embedded SPIR-V variant.
function(shader name stage)
  set(defines)
  foreach(d ${ARGN})
    list(APPEND defines -D${d})
  endforeach()
  add_custom_command(
    OUTPUT ${SHADER_OUT}/${name}.h
    COMMAND ${Vulkan_GLSLANG_VALIDATOR_EXECUTABLE} -V --target-env vulkan1.3 -I${SHADER_DIR} ${defines}
            --vn shader_${name} -o ${SHADER_OUT}/${name}.h ${SHADER_DIR}/${stage}
    DEPENDS ${SHADER_DIR}/${stage} ${SHADER_HEADERS}
    COMMENT "glslangValidator ${stage} ${defines}"
    VERBATIM)
  set(EMBEDDED_SHADERS ${EMBEDDED_SHADERS} ${SHADER_OUT}/${name}.h PARENT_SCOPE)
endfunction()
shader(gbuffer_vert gbuffer.vert)
shader(gbuffer_frag gbuffer.frag)
shader(forward_vert forward.vert)
shader(forward_frag forward.frag)
# Storage-image format qualifiers must match the G-buffer's formats: one variant per precision.
shader(tile_bounds_comp tile_bounds.comp GBUFFER_GEOMETRY_FORMAT=rgba32f)
shader(tile_bounds_fp16_comp tile_bounds.comp GBUFFER_GEOMETRY_FORMAT=rgba16f)
shader(cull_coarse_comp cull_coarse.comp)
shader(cull_fine_comp cull_fine.comp)
shader(tile_surface_comp tile_surface.comp GBUFFER_GEOMETRY_FORMAT=rgba32f)
shader(tile_surface_fp16_comp tile_surface.comp GBUFFER_GEOMETRY_FORMAT=rgba16f)
shader(light_cut_comp light_cut.comp)
shader(light_tree_refit_comp light_tree_refit.comp)
shader(lighting_comp lighting.comp GBUFFER_GEOMETRY_FORMAT=rgba32f)
shader(lighting_fp16_comp lighting.comp GBUFFER_GEOMETRY_FORMAT=rgba16f)
shader(present_comp present.comp)
shader(present_gbuffer_comp present_gbuffer.comp GBUFFER_GEOMETRY_FORMAT=rgba32f)
shader(present_gbuffer_fp16_comp present_gbuffer.comp GBUFFER_GEOMETRY_FORMAT=rgba16f)
shader(roofline_phong_comp roofline_phong.comp)
shader(roofline_fma_comp roofline_fma.comp)

# --- The embedded default scene: assets/default_scene.json as a string literal ---
set(DEFAULT_SCENE ${CMAKE_SOURCE_DIR}/assets/default_scene.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEFAULT_SCENE})
file(READ ${DEFAULT_SCENE} DEFAULT_SCENE_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/default_scene_text.cpp
     CONTENT "// Generated from assets/default_scene.json by CMake.\nnamespace scene { extern const char* const default_scene_text; const char* const default_scene_text = R\"shadelab_scene(@DEFAULT_SCENE_TEXT@)shadelab_scene\"; }\n"
     @ONLY)

# --- The renderer as a library: the app and the tests link it ---
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS
     src/gpu/*.cpp src/scene/*.cpp src/model/*.cpp src/render/*.cpp src/io/*.cpp src/bench/*.cpp)
add_library(shadelab_core STATIC ${CORE_SOURCES} ${EMBEDDED_SHADERS} ${CMAKE_BINARY_DIR}/generated/default_scene_text.cpp)
target_include_directories(shadelab_core PUBLIC src shaders PRIVATE ${SHADER_OUT})
target_link_libraries(shadelab_core PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json OpenEXR::OpenEXR
                      PRIVATE PkgConfig::STB TinyGLTF::TinyGLTF)
# {VK_STRUCTURE_TYPE_...} zero-fills the rest of a Vulkan struct on purpose.
# -Wshadow: a name that hides a member or an outer variable reads as the one it hides.
# -Wconversion: narrowing that may change a value (double to float, 64- to 32-bit integers, large
# integers to floating point) is written out: the GPU path is judged against a double-precision
# model, and a silent double-to-float is a precision bug. Its sign part (-Wsign-conversion) is left
# out: about a hundred warnings, nearly all int pixel indices into size_t containers, whose casts
# would hide more than they show.
set(SHADELAB_WARNINGS -Wall -Wextra -Wshadow -Wconversion -Wno-missing-field-initializers)
# tools/build.sh (and so CI) turns warnings into errors: the build stays warning-free.
option(SHADELAB_WERROR "Treat compiler warnings as errors" OFF)
if(SHADELAB_WERROR)
  list(APPEND SHADELAB_WARNINGS -Werror)
endif()
target_compile_options(shadelab_core PRIVATE ${SHADELAB_WARNINGS})
# The sanitizers' suite spends most of its time in the CPU model (every GPU path is checked
# against it per pixel): at -O2 it keeps every check and inlines GLM's small functions.
if(SHADELAB_SANITIZE)
  file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS src/model/*.cpp)
  set_source_files_properties(${MODEL_SOURCES} PROPERTIES COMPILE_OPTIONS -O2)
endif()

# --- The viewer: GLFW for the window, Dear ImGui (Debian's libimgui-dev, with its GLFW and Vulkan
# backends compiled in) for the overlay ---
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
file(GLOB VIEWER_SOURCES CONFIGURE_DEPENDS src/viewer/*.cpp)
add_library(shadelab_viewer STATIC ${VIEWER_SOURCES})
# libimgui.a's GLFW backend calls GLFW: ImGui comes first on the link line.
target_link_libraries(shadelab_viewer PUBLIC shadelab_core PRIVATE PkgConfig::IMGUI PUBLIC PkgConfig::GLFW)
# glfw3.h declares glfwCreateWindowSurface only with this, for every file that includes it.
target_compile_definitions(shadelab_viewer PRIVATE GLFW_INCLUDE_VULKAN)
target_compile_options(shadelab_viewer PRIVATE ${SHADELAB_WARNINGS})

file(GLOB APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(shadelab ${APP_SOURCES})
target_link_libraries(shadelab PRIVATE shadelab_core shadelab_viewer)
# Where `shadelab bench` finds tools/report.py and its virtual environment (tools/setup_report.sh).
target_compile_definitions(shadelab PRIVATE SHADELAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(shadelab PRIVATE ${SHADELAB_WARNINGS})
if(SHADELAB_SANITIZE)
  target_sources(shadelab PRIVATE src/sanitizer_options.cpp)
endif()

# --- Tests: headless on lavapipe, validation layers on ---
option(SHADELAB_TESTS "Build the tests" ON)
if(SHADELAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
