# Generated protobuf + gRPC code of the service contract, in small static libraries so that
# only the service layer (server/, client/lib) sees gRPC and protobuf headers.
set(ACSMESH_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(ACSMESH_PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${ACSMESH_PROTO_GEN_DIR})

# acsmesh_proto_library(NAME file.proto...): protoc + grpc_cpp_plugin into one static library.
function(acsmesh_proto_library name)
  set(srcs)
  foreach(rel ${ARGN})
    string(REGEX REPLACE "\\.proto$" "" base ${rel})
    set(out ${ACSMESH_PROTO_GEN_DIR}/${base}.pb.cc ${ACSMESH_PROTO_GEN_DIR}/${base}.pb.h
            ${ACSMESH_PROTO_GEN_DIR}/${base}.grpc.pb.cc ${ACSMESH_PROTO_GEN_DIR}/${base}.grpc.pb.h)
    add_custom_command(
      OUTPUT ${out}
      COMMAND protobuf::protoc
      ARGS --proto_path=${ACSMESH_PROTO_DIR} --cpp_out=${ACSMESH_PROTO_GEN_DIR}
           --grpc_out=${ACSMESH_PROTO_GEN_DIR}
           --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin> ${ACSMESH_PROTO_DIR}/${rel}
      DEPENDS ${ACSMESH_PROTO_DIR}/${rel} protobuf::protoc gRPC::grpc_cpp_plugin
      COMMENT "protoc ${rel}" VERBATIM)
    list(APPEND srcs ${out})
  endforeach()
  add_library(${name} STATIC ${srcs})
  # SYSTEM: generated code is not ours to keep warning-free.
  target_include_directories(${name} SYSTEM PUBLIC ${ACSMESH_PROTO_GEN_DIR})
  target_link_libraries(${name} PUBLIC gRPC::grpc++ protobuf::libprotobuf)
endfunction()

acsmesh_proto_library(acsmesh_proto acsmesh/v1/remesher.proto)
# Health client stubs: never linked into the server (libgrpc++ has the service built in).
acsmesh_proto_library(acsmesh_health_proto grpc/health/v1/health.proto)

# Python modules for client/python, generated with the same protoc and grpc_python_plugin.
find_program(ACSMESH_GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(ACSMESH_GRPC_PYTHON_PLUGIN)
  set(ACSMESH_PYTHON_GEN_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "generated python")
  set(py_out ${ACSMESH_PYTHON_GEN_DIR}/acsmesh/v1/remesher_pb2.py
             ${ACSMESH_PYTHON_GEN_DIR}/acsmesh/v1/remesher_pb2_grpc.py
             ${ACSMESH_PYTHON_GEN_DIR}/health_pb2.py ${ACSMESH_PYTHON_GEN_DIR}/health_pb2_grpc.py)
  add_custom_command(
    OUTPUT ${py_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ACSMESH_PYTHON_GEN_DIR}
    COMMAND protobuf::protoc --proto_path=${ACSMESH_PROTO_DIR}
            --python_out=${ACSMESH_PYTHON_GEN_DIR} --grpc_python_out=${ACSMESH_PYTHON_GEN_DIR}
            --plugin=protoc-gen-grpc_python=${ACSMESH_GRPC_PYTHON_PLUGIN}
            acsmesh/v1/remesher.proto
    # Health at the top level: a generated grpc/ folder would shadow the grpc package.
    COMMAND protobuf::protoc --proto_path=${ACSMESH_PROTO_DIR}/grpc/health/v1
            --python_out=${ACSMESH_PYTHON_GEN_DIR} --grpc_python_out=${ACSMESH_PYTHON_GEN_DIR}
            --plugin=protoc-gen-grpc_python=${ACSMESH_GRPC_PYTHON_PLUGIN} health.proto
    DEPENDS ${ACSMESH_PROTO_DIR}/acsmesh/v1/remesher.proto
            ${ACSMESH_PROTO_DIR}/grpc/health/v1/health.proto
    WORKING_DIRECTORY ${ACSMESH_PROTO_DIR}
    COMMENT "protoc python" VERBATIM)
  add_custom_target(acsmesh_python_proto ALL DEPENDS ${py_out})
endif()
