# The wire and checkpoint schemas: every .proto here becomes part of the `proto` library.
file(GLOB protos CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
add_library(proto STATIC ${protos} ${CMAKE_CURRENT_SOURCE_DIR}/proto.cc)
if(protos)
  protobuf_generate(TARGET proto LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                    PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
endif()
target_include_directories(proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(proto PUBLIC protobuf::libprotobuf)
