# libFuzzer targets for every parser of outside input (issue 16): telemetry windows as protobuf bytes
# and as HTTP/JSON requests, library imports, platform descriptions, UCI CSV data sets and the stored
# frames blob. ctest runs each for 30 s (labels "reliability" and "fuzz": `ctest -LE fuzz` leaves
# them out); run_all_fuzzers.sh runs each for a million executions (the long form, make reliability).
#
# The project builds with the default compiler, so the code the parsers run through is compiled a
# second time here, with clang, libFuzzer's coverage and the sanitizers: one custom command per
# source into one archive that every target links (the linker takes only the members a target
# reaches), with the include paths and definitions of comot_server, whose build sees all of it.
find_program(COMOT_CLANGXX NAMES clang++ clang++-14 REQUIRED)

set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
# /usr/include is left out: named with -I it would come before clang's own C++ headers.
set(fuzz_compile ${COMOT_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer-no-link ${fuzz_sanitizers}
    "-I$<JOIN:$<FILTER:$<REMOVE_DUPLICATES:$<TARGET_PROPERTY:comot_server,INCLUDE_DIRECTORIES>>,EXCLUDE,^/usr/include$>,$<SEMICOLON>-I>"
    "-D$<JOIN:$<TARGET_PROPERTY:comot_server,COMPILE_DEFINITIONS>,$<SEMICOLON>-D>")

# The project's sources the parsers run through, as the server runs them up to storing what it
# was sent, and those their objects reference (a link error names one missing here).
set(fuzz_project_sources
  engine/features/feature_view.cc
  engine/features/neighbour_grid.cc
  engine/features/temporal_features.cc
  engine/platform/platform_description.cc
  engine/platform/platform_json.cc
  engine/platform/swarm_params.cc
  engine/platform/trajectory_features.cc
  engine/recognition/cart.cc
  engine/recognition/decision_tree.cc
  engine/recognition/evaluation.cc
  engine/recognition/knowledge_base.cc
  engine/recognition/uci_csv.cc
  engine/transfer/algorithm1.cc
  engine/transfer/feature_distribution.cc
  engine/transfer/grounded_configuration.cc
  engine/transfer/robot_data.cc
  engine/transfer/robot_recognition.cc
  engine/transfer/source_statistics.cc
  engine/transfer/transfer_library.cc
  storage/frames_codec.cc
  storage/validation.cc
  contract/proto_json.cc
  contract/status_codes.cc
  contract/token_file.cc
  contract/types_conversion.cc
  server/core/library_versions.cc
  server/core/stored_frames.cc
  server/core/telemetry_window.cc
  server/auth.cc
  server/grpc_status.cc
  server/http_router.cc
  server/message_fields.cc
  server/metrics.cc
  server/process_metrics.cc
  server/telemetry_conversion.cc
  server/types_conversion.cc)
list(TRANSFORM fuzz_project_sources PREPEND ${PROJECT_SOURCE_DIR}/)
set(fuzz_generated_sources
  ${PROJECT_BINARY_DIR}/proto/comot/v1/types.pb.cc
  ${PROJECT_BINARY_DIR}/proto/comot/v1/telemetry.pb.cc
  ${PROJECT_BINARY_DIR}/data/embedded_PlatformsJson.cc
  ${PROJECT_BINARY_DIR}/data/embedded_KnowledgeBaseJson.cc
  ${PROJECT_BINARY_DIR}/data/embedded_SourceStatisticsJson.cc)

# Compiles one source into objects/ (its path below the source or build tree kept, so names never
# clash) and returns the object's path in `out`; clang's depfile makes header changes rebuild it.
function(comot_fuzz_object source out)
  cmake_path(IS_PREFIX PROJECT_BINARY_DIR "${source}" in_build_tree)
  if(in_build_tree)
    cmake_path(RELATIVE_PATH source BASE_DIRECTORY ${PROJECT_BINARY_DIR} OUTPUT_VARIABLE relative)
    set(relative generated/${relative})
  else()
    cmake_path(RELATIVE_PATH source BASE_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE relative)
  endif()
  set(object ${CMAKE_CURRENT_BINARY_DIR}/objects/${relative}.o)
  cmake_path(GET object PARENT_PATH object_dir)
  file(MAKE_DIRECTORY ${object_dir})
  add_custom_command(
    OUTPUT ${object}
    COMMAND ${fuzz_compile} -MD -MF ${object}.d -c ${source} -o ${object}
    DEPENDS ${source}
    DEPFILE ${object}.d
    COMMENT "Compiling ${relative} for the fuzz targets"
    COMMAND_EXPAND_LISTS VERBATIM)
  set(${out} ${object} PARENT_SCOPE)
endfunction()

set(fuzz_archive ${CMAKE_CURRENT_BINARY_DIR}/libcomot_fuzz_support.a)
set(archive_objects)
foreach(source IN LISTS fuzz_project_sources fuzz_generated_sources ITEMS ${CMAKE_CURRENT_SOURCE_DIR}/window_pipeline.cc)
  comot_fuzz_object(${source} object)
  list(APPEND archive_objects ${object})
endforeach()
add_custom_command(
  OUTPUT ${fuzz_archive}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${fuzz_archive}
  COMMAND ${CMAKE_AR} qcs ${fuzz_archive} ${archive_objects}
  DEPENDS ${archive_objects}
  COMMENT "Archiving the code the fuzz targets run through"
  VERBATIM)

# comot_fuzz_target(<name> <TestName> <libraries…>): the fuzz target <name>.cc of this directory,
# linked with the archive and the system libraries it needs (-l…), and its ctest
# fuzz.<TestName>Survives30Seconds on seeds/<name>/ through run_fuzzer.sh.
set(fuzz_binaries)
function(comot_fuzz_target name test)
  comot_fuzz_object(${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc object)
  set(binary ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_custom_command(
    OUTPUT ${binary}
    COMMAND ${COMOT_CLANGXX} -fsanitize=fuzzer ${fuzz_sanitizers} ${object} ${fuzz_archive} ${ARGN} -o ${binary}
    DEPENDS ${object} ${fuzz_archive}
    COMMENT "Linking the fuzz target ${name}"
    VERBATIM)
  set(fuzz_binaries ${fuzz_binaries} ${binary} PARENT_SCOPE)
  add_test(NAME fuzz.${test}Survives30Seconds COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh ${binary} --seconds 30)
  set_tests_properties(fuzz.${test}Survives30Seconds PROPERTIES TIMEOUT 120 LABELS "reliability;fuzz")
endfunction()

comot_fuzz_target(telemetry_window_proto_fuzzer TelemetryWindowProto -lprotobuf)
comot_fuzz_target(telemetry_window_json_fuzzer TelemetryWindowJson
                  -lprotobuf -lgrpc++ -lgpr -lprometheus-cpp-core -lspdlog -lfmt)
comot_fuzz_target(library_import_fuzzer LibraryImport)
comot_fuzz_target(platform_description_fuzzer PlatformDescription)
comot_fuzz_target(uci_csv_fuzzer UciCsv)
comot_fuzz_target(frames_codec_fuzzer FramesCodec)

# One target drives every command above, so none of them runs twice in a parallel build.
add_custom_target(comot_fuzzers ALL DEPENDS ${fuzz_binaries})
add_dependencies(comot_fuzzers comot_proto comot_bundled_data)
