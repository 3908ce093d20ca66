cmake_minimum_required(VERSION 3.18)
project(scpcore VERSION 0.22.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The test command and CI compile the engine several times with the same flags (pip's build, the ctest build, the
# wheel): ccache, where installed, compiles each source once.
find_program(SCPCORE_CCACHE ccache)
if(SCPCORE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${SCPCORE_CCACHE}")
endif()

option(SCPCORE_BUILD_TESTS "Build the C++ unit tests (ctest)" OFF)
option(SCPCORE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SCPCORE_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# Double-precision Bullet: contact-rich scenes stay stable and states keep full precision.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(EIGEN REQUIRED IMPORTED_TARGET eigen3)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
# Debian's packaged stb (libstb-dev): stb_image decodes textures.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# Headers only: libEGL and libOSMesa are opened with dlopen at run time (render/*_context.cpp).
pkg_check_modules(EGL REQUIRED egl)
pkg_check_modules(OSMESA REQUIRED osmesa)
find_package(nlohmann_json 3 REQUIRED)

set(SCPCORE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-unused-parameter)
if(SCPCORE_FUZZ)
  set(SCPCORE_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SCPCORE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# One static library per layer, each linking only the layers below it (the floor order of DESIGN.md: common, model,
# physics, render, batch, envs, capi); only render gets the GL and EGL/OSMesa include folders, and no header
# outside render includes GL's (render/renderer.h forward-declares its GL entry points). tests/test_structure.py
# checks every #include against the same table.
add_library(scpcore_common INTERFACE)
target_include_directories(scpcore_common INTERFACE cpp/include cpp/src)
# One version for the library and its tests: scp_version() returns it, the Python package checks it at import.
target_compile_definitions(scpcore_common INTERFACE SCPCORE_VERSION="${PROJECT_VERSION}")
target_link_libraries(scpcore_common INTERFACE PkgConfig::EIGEN Threads::Threads)

function(scpcore_layer name)
  add_library(${name} STATIC ${ARGN})
  target_compile_options(${name} PRIVATE ${SCPCORE_WARNINGS})
endfunction()

scpcore_layer(scpcore_model
  cpp/src/model/file_text.cpp
  cpp/src/model/urdf_loader.cpp
  cpp/src/model/robot_loaders.cpp
  cpp/src/model/mesh_loader.cpp
  cpp/src/model/texture_loader.cpp
  cpp/src/model/shape_geometry.cpp
  cpp/src/model/scene_randomizer.cpp
  cpp/src/model/supports.cpp
  cpp/src/model/scene_loader.cpp
  cpp/src/model/schedule.cpp
  cpp/src/model/carried_links.cpp
  cpp/src/model/kinematics.cpp
  cpp/src/model/model.cpp
  cpp/src/model/model_options.cpp
  cpp/src/model/drives.cpp
  cpp/src/model/drive_laws.cpp
  cpp/src/model/grip_point.cpp)
target_link_libraries(scpcore_model PUBLIC scpcore_common PkgConfig::URDFDOM PkgConfig::TINYXML PkgConfig::ASSIMP
  PkgConfig::STB nlohmann_json::nlohmann_json)

scpcore_layer(scpcore_physics
  cpp/src/physics/collision_shapes.cpp
  cpp/src/physics/world.cpp
  cpp/src/physics/world_state.cpp
  cpp/src/physics/model_physics.cpp
  cpp/src/physics/start_sampler.cpp
  cpp/src/physics/direct_solver.cpp
  cpp/src/physics/friction_pruning_solver.cpp
  cpp/src/physics/solver_counters.cpp
  cpp/src/physics/tree_dynamics.cpp
  cpp/src/physics/constraint_newton.cpp
  cpp/src/physics/generalized_stepper.cpp
  cpp/src/physics/stepper.cpp)
target_link_libraries(scpcore_physics PUBLIC scpcore_model PkgConfig::BULLET)

scpcore_layer(scpcore_render
  cpp/src/render/gl_api.cpp
  cpp/src/render/gl_context.cpp
  cpp/src/render/egl_context.cpp
  cpp/src/render/osmesa_context.cpp
  cpp/src/render/primitive_mesh.cpp
  cpp/src/render/renderer.cpp)
target_include_directories(scpcore_render SYSTEM PRIVATE ${EGL_INCLUDE_DIRS} ${OSMESA_INCLUDE_DIRS})
target_link_libraries(scpcore_render PUBLIC scpcore_physics ${CMAKE_DL_LIBS})

scpcore_layer(scpcore_batch cpp/src/batch/pool.cpp)
target_link_libraries(scpcore_batch PUBLIC scpcore_render)

# Every task's file (envs/tasks/<name>.cpp): a new task is its file and its entry in task_registry.cpp.
file(GLOB SCPCORE_TASK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/envs/tasks/*.cpp)
scpcore_layer(scpcore_envs
  cpp/src/envs/task.cpp
  cpp/src/envs/task_registry.cpp
  ${SCPCORE_TASK_SOURCES}
  cpp/src/envs/env_batch.cpp
  cpp/src/envs/start_bank.cpp)
target_link_libraries(scpcore_envs PUBLIC scpcore_batch)

# The whole engine below the C ABI, for the library, the C++ tests and the fuzz targets.
add_library(scpcore_engine INTERFACE)
target_link_libraries(scpcore_engine INTERFACE scpcore_envs)

# The C ABI, one source per section of scpcore.h.
set(SCPCORE_CAPI_SOURCES cpp/src/capi/common_api.cpp cpp/src/capi/model_api.cpp cpp/src/capi/world_api.cpp
    cpp/src/capi/renderer_api.cpp cpp/src/capi/pool_api.cpp cpp/src/capi/envs_api.cpp)
add_library(scpcore SHARED ${SCPCORE_CAPI_SOURCES})
target_compile_options(scpcore PRIVATE ${SCPCORE_WARNINGS})
target_link_libraries(scpcore PRIVATE scpcore_engine)
# Export only the scp_ C ABI; the engine and its dependencies stay internal.
target_link_options(scpcore PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/capi/exports.map"
  "-Wl,--no-undefined")

if(SKBUILD)
  # Provenance for results made by the installed wheel (scpcore.runs.files.source_provenance): the commit built
  # and whether tracked files differed from it; "unknown" outside a git checkout.
  execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                  OUTPUT_VARIABLE SCPCORE_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE commit_status
                  ERROR_QUIET)
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                  OUTPUT_VARIABLE SCPCORE_CHANGES RESULT_VARIABLE status_status ERROR_QUIET)
  if(NOT commit_status EQUAL 0 OR NOT status_status EQUAL 0)
    set(SCPCORE_COMMIT "unknown")
    set(SCPCORE_TREE "unknown")
  elseif(SCPCORE_CHANGES STREQUAL "")
    set(SCPCORE_TREE "clean")
  else()
    set(SCPCORE_TREE "modified")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/provenance.json
       "{\"commit\": \"${SCPCORE_COMMIT}\", \"tree\": \"${SCPCORE_TREE}\"}\n")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/provenance.json DESTINATION scpcore)
  install(TARGETS scpcore LIBRARY DESTINATION scpcore)
  install(FILES cpp/include/scpcore/scpcore.h DESTINATION scpcore/include/scpcore)
  install(DIRECTORY assets/ DESTINATION scpcore/assets)
endif()

if(SCPCORE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  foreach(test_name test_model test_meshes_and_scenes test_physics test_determinism test_render test_capi test_pool
                    test_envs test_schedules test_shipped_urdfs test_generalized test_closed_form)
    add_executable(${test_name} cpp/tests/${test_name}.cpp)
    target_compile_options(${test_name} PRIVATE ${SCPCORE_WARNINGS})
    target_compile_definitions(${test_name} PRIVATE SCPCORE_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/assets")
    target_link_libraries(${test_name} PRIVATE scpcore_engine GTest::gtest GTest::gtest_main)
    add_test(NAME ${test_name} COMMAND ${test_name})
    if(SCPCORE_SANITIZE)
      set_tests_properties(${test_name} PROPERTIES ENVIRONMENT
        "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/cpp/tests/lsan.supp:print_suppressions=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
    endif()
  endforeach()
  target_link_libraries(test_capi PRIVATE scpcore)
endif()

if(SCPCORE_FUZZ)
  # clang links no sanitizer runtime into a shared library, so libscpcore.so (with --no-undefined) is left out.
  set_target_properties(scpcore PROPERTIES EXCLUDE_FROM_ALL ON)
  # Each target drives the C ABI (compiled in, so coverage reaches it) with bytes from libFuzzer.
  foreach(fuzz_name fuzz_state fuzz_model fuzz_batch)
    add_executable(${fuzz_name} cpp/fuzz/${fuzz_name}.cpp ${SCPCORE_CAPI_SOURCES})
    target_compile_options(${fuzz_name} PRIVATE ${SCPCORE_WARNINGS})
    target_compile_definitions(${fuzz_name} PRIVATE SCPCORE_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/assets")
    target_link_libraries(${fuzz_name} PRIVATE scpcore_engine)
    target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
