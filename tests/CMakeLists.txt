find_package(doctest REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# doctest_discover_tests (Debian doctest-dev: /usr/lib/cmake/doctest/doctest.cmake).
include(${doctest_DIR}/doctest.cmake)

# One doctest executable per tier. After each is built, doctest's CMake
# discovery lists its test cases and every case becomes its own ctest test,
# named "<tier>/<case>" and labelled with its tier (core, io, capture,
# interop, render, ui), so a failure names the case, `ctest -L render` runs a
# tier and `ctest -j` balances the cases over the cores. Each case runs in
# its own process; scratch folders are per case (test_util.cpp).
# Per-case time limits, a few times the slowest case of each tier measured
# with ctest -j2 on a busy 2-core machine (io: the h5dump comparison, ~105 s;
# interop: the long glTF take, ~11 s; every other case under ~30 s).
# A name with ';' would be split by the discovery: use ',' in case names.
set(ROSEMOTION_TEST_TIMEOUT_core 300)
set(ROSEMOTION_TEST_TIMEOUT_io 600)
set(ROSEMOTION_TEST_TIMEOUT_capture 300)
set(ROSEMOTION_TEST_TIMEOUT_interop 600)
set(ROSEMOTION_TEST_TIMEOUT_render 300)
set(ROSEMOTION_TEST_TIMEOUT_ui 300)
set(ROSEMOTION_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
foreach(tier core io capture interop render ui)
  file(GLOB tier_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}_*.cpp)
  if(NOT tier_sources)
    continue()
  endif()
  add_executable(test_${tier} test_main.cpp test_util.cpp ${tier_sources})
  target_link_libraries(test_${tier} PRIVATE rosemotion_engine rosemotion_bench doctest::doctest nlohmann_json::nlohmann_json
    TinyGLTF::TinyGLTF rosemotion_warnings)
  target_include_directories(test_${tier} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${tier} PRIVATE
    ROSEMOTION_TEST_DATA="${ROSEMOTION_TEST_DATA}"
    ROSEMOTION_TEST_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}"
    ROSEMOTION_BINARY_DIR="${CMAKE_BINARY_DIR}"
    ROSEMOTION_EXE="$<TARGET_FILE:rosemotion>")
  add_dependencies(test_${tier} rosemotion)
  if(tier STREQUAL "capture")
    target_link_libraries(test_${tier} PRIVATE rosemotion_capture)
  endif()
  doctest_discover_tests(test_${tier} TEST_PREFIX "${tier}/"
    PROPERTIES LABELS ${tier} TIMEOUT ${ROSEMOTION_TEST_TIMEOUT_${tier}})
endforeach()

# Stand-in libLeapC libraries for the LeapC source tests (leapc_stub/), one per
# layout family of docs/recording.md 4.2: build/tests/leapc-v{3,4,5}/libLeapC.so.
if(TARGET test_capture)
  foreach(v 3 4 5)
    add_library(leapc_stub_v${v} SHARED leapc_stub/stub_leapc.cpp)
    target_compile_definitions(leapc_stub_v${v} PRIVATE STUB_LEAPC_MAJOR=${v})
    target_include_directories(leapc_stub_v${v} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine/capture)
    target_link_libraries(leapc_stub_v${v} PRIVATE rosemotion_engine rosemotion_warnings)
    # Export only the Leap* functions, not the engine linked into it.
    target_link_options(leapc_stub_v${v} PRIVATE -Wl,--exclude-libs,ALL)
    set_target_properties(leapc_stub_v${v} PROPERTIES OUTPUT_NAME LeapC SOVERSION ${v}
      CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/leapc-v${v})
    add_dependencies(test_capture leapc_stub_v${v})
  endforeach()
  target_compile_definitions(test_capture PRIVATE ROSEMOTION_LEAPC_STUB_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()

# The interop tier also reads the files we write with the assimp library
# (Debian libassimp-dev, installed by scripts/setup.sh). Without it the
# interop tests fail with a message saying so; other tiers are unaffected.
if(TARGET test_interop)
  find_package(assimp CONFIG QUIET)
  if(assimp_FOUND)
    target_link_libraries(test_interop PRIVATE assimp::assimp)
    target_compile_definitions(test_interop PRIVATE ROSEMOTION_HAVE_ASSIMP=1)
  else()
    message(WARNING "libassimp-dev not found: the interop tests will fail (run scripts/setup.sh)")
  endif()
endif()

# A stand-in AnyBodyCon for the `anybody run` tests (tests/tools/fake_anybodycon.cpp).
add_executable(fake_anybodycon tools/fake_anybodycon.cpp)
target_link_libraries(fake_anybodycon PRIVATE rosemotion_engine rosemotion_warnings)
foreach(tier core io interop)
  if(TARGET test_${tier})
    add_dependencies(test_${tier} fake_anybodycon)
    target_compile_definitions(test_${tier} PRIVATE ROSEMOTION_FAKE_ANYBODYCON="$<TARGET_FILE:fake_anybodycon>")
  endif()
endforeach()

# The render tier draws with the renderer on OSMesa (Debian libosmesa6,
# loaded at run time) and compares pictures with the baselines in
# tests/baselines (see README.md: accepting a new baseline).
foreach(tier render ui)
  if(TARGET test_${tier})
    target_link_libraries(test_${tier} PRIVATE rosemotion_render)
    target_compile_definitions(test_${tier} PRIVATE
      ROSEMOTION_BASELINES="${CMAKE_CURRENT_SOURCE_DIR}/baselines"
      ROSEMOTION_IMAGE_OUT="${CMAKE_BINARY_DIR}/test-images")
  endif()
endforeach()

# The ui tier runs the editor library headless (OSMesa) and the real window
# under xvfb-run (Debian xvfb, installed by scripts/setup.sh).
if(TARGET test_ui)
  target_link_libraries(test_ui PRIVATE rosemotion_editor rosemotion_capture)
  # The capture panel's tests use the stand-in libLeapC and AnyBodyCon too (ui_live.cpp).
  if(TARGET leapc_stub_v5)
    add_dependencies(test_ui leapc_stub_v5)
    target_compile_definitions(test_ui PRIVATE ROSEMOTION_LEAPC_STUB_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  endif()
  add_dependencies(test_ui fake_anybodycon)
  target_compile_definitions(test_ui PRIVATE ROSEMOTION_FAKE_ANYBODYCON="$<TARGET_FILE:fake_anybodycon>")
endif()

# House style, checked on the sources (label "style"): every C++ file follows
# .clang-format, no function is over 100 lines without a reason comment, and
# every docs/*.md the code cites is in the repository.
add_test(NAME style/clang-format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
add_test(NAME style/long-functions COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/long_functions.py --check
  ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/app)
add_test(NAME style/doc-citations COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_doc_refs.sh)
set_tests_properties(style/clang-format style/long-functions style/doc-citations PROPERTIES LABELS style TIMEOUT 120)
