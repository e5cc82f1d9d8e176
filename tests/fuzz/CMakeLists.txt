# Fuzz targets for every decoder of outside data (docs/reliability.md, "Fuzzing").
# With CANYON_FUZZ (clang, scripts/fuzz) each target is a libFuzzer program canyon-fuzz-NAME built
# with AddressSanitizer and UndefinedBehaviorSanitizer. In the ordinary build each target is
# compiled with replay_main.cpp instead, and ctest replays its seeds and every input that once
# crashed it (regressions/NAME/), so a fixed crash stays fixed.
set(CANYON_FUZZ_SEED_DIR ${CMAKE_CURRENT_BINARY_DIR}/seeds)

# canyon_fuzz_target(NAME LIBRARIES... SEEDS dirs...)
function(canyon_fuzz_target name)
  cmake_parse_arguments(FT "" "" "LIBRARIES;SEEDS" ${ARGN})
  foreach(lib ${FT_LIBRARIES})
    if(NOT TARGET ${lib})
      return()  # e.g. the DDS targets in a build without DDS
    endif()
  endforeach()
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(CANYON_FUZZ)
    add_executable(canyon-fuzz-${name} ${name}_fuzz.cpp)
    target_compile_options(canyon-fuzz-${name} PRIVATE ${CANYON_FUZZ_INSTRUMENT})
    target_link_options(canyon-fuzz-${name} PRIVATE -fsanitize=fuzzer)
    set(exe canyon-fuzz-${name})
    add_dependencies(canyon-fuzzers ${exe})
  else()
    add_executable(canyon-fuzz-replay-${name} ${name}_fuzz.cpp replay_main.cpp)
    set(exe canyon-fuzz-replay-${name})
    set(inputs ${FT_SEEDS})
    if(EXISTS ${regressions})
      list(APPEND inputs ${regressions})
    endif()
    add_test(NAME fuzz.replay.${name} COMMAND ${exe} ${inputs})
    set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS fuzz)
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${FT_LIBRARIES})
  # The seed list for scripts/fuzz: one directory a line.
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${name}.seeds CONTENT "$<JOIN:${FT_SEEDS};${regressions},\n>\n")
endfunction()

# Generated seeds (UBX frames, wire samples, RINEX files): written at build time, never checked in.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(kind ubx_decoder wire_samples journal_rows rinex_reader)
  add_custom_command(OUTPUT ${CANYON_FUZZ_SEED_DIR}/${kind}/.stamp
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.py ${kind} ${CANYON_FUZZ_SEED_DIR}/${kind}
    COMMAND ${CMAKE_COMMAND} -E touch ${CANYON_FUZZ_SEED_DIR}/${kind}/.stamp
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.py
    COMMENT "fuzz seeds: ${kind}")
endforeach()
add_custom_target(canyon-fuzz-seeds ALL DEPENDS ${CANYON_FUZZ_SEED_DIR}/ubx_decoder/.stamp
                                                ${CANYON_FUZZ_SEED_DIR}/wire_samples/.stamp
                                                ${CANYON_FUZZ_SEED_DIR}/journal_rows/.stamp
                                                ${CANYON_FUZZ_SEED_DIR}/rinex_reader/.stamp)
if(CANYON_FUZZ)
  add_custom_target(canyon-fuzzers DEPENDS canyon-fuzz-seeds)
endif()

# The code the targets fuzz is instrumented and runs optimised, as it does in use (everything else
# is built plain at -O0, see the top-level CMakeLists.txt): the decoders' libraries and the two
# decoders inside larger ones. A decoder added elsewhere must be named here, or it is fuzzed blind.
if(CANYON_FUZZ)
  foreach(decoder canyon_gnss canyon_log canyon_adapters canyon_sim canyon_wire_conversions canyon_record)
    if(TARGET ${decoder})
      target_compile_options(${decoder} PRIVATE ${CANYON_FUZZ_INSTRUMENT})
    endif()
  endforeach()
  set(decoder_sources ${CANYON_SOURCE_DIR}/solver/core/estimator_options.cpp ${CANYON_SOURCE_DIR}/server/journal.cpp)
  set_source_files_properties(${CANYON_SOURCE_DIR}/solver/core/estimator_options.cpp
                              DIRECTORY ${CANYON_SOURCE_DIR}/solver PROPERTIES COMPILE_OPTIONS "${CANYON_FUZZ_INSTRUMENT}")
  set_source_files_properties(${CANYON_SOURCE_DIR}/server/journal.cpp
                              DIRECTORY ${CANYON_SOURCE_DIR}/server PROPERTIES COMPILE_OPTIONS "${CANYON_FUZZ_INSTRUMENT}")

  # CANYON_FUZZ_PREBUILT: a Release build of the same tree (scripts/fuzz passes build/ when it has
  # one). The libraries the targets only link and never run (the estimators, the evaluation, the
  # server) are then archived from that build's objects instead of being compiled again, which was
  # about half of the fuzz build's time; their decoder files above are still compiled here,
  # instrumented. The objects are GCC's, linked with clang's: the same C++ ABI and libstdc++.
  if(CANYON_FUZZ_PREBUILT)
    foreach(library canyon_solver canyon_evaluation canyon_server_core)
      if(NOT TARGET ${library})
        continue()
      endif()
      get_target_property(library_source_dir ${library} SOURCE_DIR)
      get_target_property(library_binary_dir ${library} BINARY_DIR)
      file(RELATIVE_PATH binary_subdir ${CMAKE_BINARY_DIR} ${library_binary_dir})
      set(object_dir ${CANYON_FUZZ_PREBUILT}/${binary_subdir}/CMakeFiles/${library}.dir)
      get_target_property(sources ${library} SOURCES)
      set(prebuilt_sources)
      foreach(source ${sources})
        cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY ${library_source_dir} NORMALIZE OUTPUT_VARIABLE absolute)
        if(NOT absolute MATCHES "\\.(cpp|c)$" OR absolute IN_LIST decoder_sources)
          list(APPEND prebuilt_sources ${absolute})
          continue()
        endif()
        file(RELATIVE_PATH relative ${library_source_dir} ${absolute})
        set(object ${object_dir}/${relative}.o)
        if(NOT EXISTS ${object})
          message(FATAL_ERROR "CANYON_FUZZ_PREBUILT: ${object} is missing: build ${library} in ${CANYON_FUZZ_PREBUILT} first "
                              "(scripts/fuzz does), or configure without CANYON_FUZZ_PREBUILT")
        endif()
        list(APPEND prebuilt_sources ${object})
      endforeach()
      set_property(TARGET ${library} PROPERTY SOURCES ${prebuilt_sources})
    endforeach()
  endif()
endif()

canyon_fuzz_target(log_reader LIBRARIES canyon::log SEEDS ${CANYON_SOURCE_DIR}/tests/data/bad_logs)
canyon_fuzz_target(ubx_decoder LIBRARIES canyon_adapters SEEDS ${CANYON_FUZZ_SEED_DIR}/ubx_decoder)
canyon_fuzz_target(rinex_reader LIBRARIES canyon_adapters SEEDS ${CANYON_FUZZ_SEED_DIR}/rinex_reader)
canyon_fuzz_target(estimator_config LIBRARIES canyon::solver SEEDS ${CANYON_SOURCE_DIR}/config/canyon.yaml)
canyon_fuzz_target(scenario_config LIBRARIES canyon_sim SEEDS ${CANYON_SOURCE_DIR}/config/scenarios)
canyon_fuzz_target(wire_samples LIBRARIES canyon_record canyon_wire_conversions SEEDS ${CANYON_FUZZ_SEED_DIR}/wire_samples)
canyon_fuzz_target(journal_rows LIBRARIES canyon_server_core SEEDS ${CANYON_FUZZ_SEED_DIR}/journal_rows)
