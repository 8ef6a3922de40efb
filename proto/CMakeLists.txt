# The message schema (arches.v1) and the small library every executable uses to read, write
# and validate it.
set(ARCHES_PROTOS
  ${CMAKE_CURRENT_SOURCE_DIR}/arches/v1/configuration.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/arches/v1/analysis.proto)
file(GLOB ARCHES_EXTRA_PROTOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/arches/v1/pipeline.proto)
list(APPEND ARCHES_PROTOS ${ARCHES_EXTRA_PROTOS})

set(ARCHES_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(ARCHES_PYTHON_OUT ${CMAKE_BINARY_DIR}/python)
file(MAKE_DIRECTORY ${ARCHES_PROTO_OUT}/arches/v1 ${ARCHES_PYTHON_OUT}/arches/v1)

set(ARCHES_PROTO_SRCS)
set(ARCHES_PROTO_PY)
foreach(proto ${ARCHES_PROTOS})
  get_filename_component(name ${proto} NAME_WE)
  set(cc ${ARCHES_PROTO_OUT}/arches/v1/${name}.pb.cc)
  set(h ${ARCHES_PROTO_OUT}/arches/v1/${name}.pb.h)
  set(py ${ARCHES_PYTHON_OUT}/arches/v1/${name}_pb2.py)
  add_custom_command(
    OUTPUT ${cc} ${h} ${py}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
            --cpp_out=${ARCHES_PROTO_OUT} --python_out=${ARCHES_PYTHON_OUT} ${proto}
    DEPENDS ${proto} protobuf::protoc
    COMMENT "protoc ${name}.proto"
    VERBATIM)
  list(APPEND ARCHES_PROTO_SRCS ${cc})
  list(APPEND ARCHES_PROTO_PY ${py})
endforeach()
# Python bindings as a package: build/python/arches/v1/*_pb2.py. The package's own
# arches/__init__.py is the Python module's (pymodule/CMakeLists.txt).
file(WRITE ${ARCHES_PYTHON_OUT}/arches/v1/__init__.py "")

add_library(arches_proto STATIC ${ARCHES_PROTO_SRCS})
target_include_directories(arches_proto PUBLIC ${ARCHES_PROTO_OUT})
target_link_libraries(arches_proto PUBLIC protobuf::libprotobuf)
set_target_properties(arches_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_custom_target(arches_python_bindings ALL DEPENDS ${ARCHES_PROTO_PY})

add_library(arches_schema STATIC
  src/ConfigurationIO.cpp
  src/ConfigurationValidator.cpp)
target_include_directories(arches_schema PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arches_schema PUBLIC arches_proto arches_core PRIVATE arches_warnings)
target_compile_definitions(arches_schema PRIVATE ARCHES_VERSION="${ARCHES_VERSION_STRING}")
