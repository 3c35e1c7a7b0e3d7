add_library(longjump_proto STATIC
  longjump/v1/config.proto
  longjump/v1/wire.proto
  longjump/v1/checkpoint.proto)
protobuf_generate(TARGET longjump_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(longjump_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(longjump_proto PUBLIC protobuf::libprotobuf)
