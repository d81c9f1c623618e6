# comot_proto: the C++ and gRPC code generated from proto/comot/v1/*.proto. Generated files live in
# the build tree; code includes them as "comot/v1/<name>.pb.h" and "comot/v1/<name>.grpc.pb.h".

# Imported targets are global so every directory linking comot_proto (server, clients, tests) sees
# them; the variable is directory-scoped and does not leak upwards.
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
find_package(Protobuf 3.21 REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(COMOT_PROTOS
  comot/v1/types.proto
  comot/v1/telemetry.proto
  comot/v1/tuning.proto
  comot/v1/library.proto
  comot/v1/jobs.proto
  comot/v1/gateway.proto
)

set(generated_dir ${CMAKE_CURRENT_BINARY_DIR})
list(TRANSFORM COMOT_PROTOS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE proto_sources)
set(generated_sources)
foreach(proto IN LISTS COMOT_PROTOS)
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  set(outputs
    ${generated_dir}/${stem}.pb.cc ${generated_dir}/${stem}.pb.h
    ${generated_dir}/${stem}.grpc.pb.cc ${generated_dir}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc
            --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
            --proto_path=${Protobuf_INCLUDE_DIRS}
            --cpp_out=${generated_dir}
            --grpc_out=${generated_dir}
            --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
            ${proto}
    # Any file may import any other, so each depends on all of them.
    DEPENDS ${proto_sources} protobuf::protoc gRPC::grpc_cpp_plugin
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Generating C++ and gRPC code for ${proto}")
  list(APPEND generated_sources ${outputs})
endforeach()

# No comot_warnings here: generated code is not ours to keep warning-free.
add_library(comot_proto STATIC ${generated_sources})
target_include_directories(comot_proto SYSTEM PUBLIC ${generated_dir})
target_link_libraries(comot_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
