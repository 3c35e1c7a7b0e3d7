set(presets_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp)
file(GLOB preset_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy/configs/*.textproto)
add_custom_command(
  OUTPUT ${presets_cpp}
  COMMAND ${CMAKE_COMMAND} -DPRESET_DIR=${PROJECT_SOURCE_DIR}/deploy/configs -DOUTPUT=${presets_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_presets.cmake
  DEPENDS ${preset_sources} ${PROJECT_SOURCE_DIR}/cmake/embed_presets.cmake
  COMMENT "Embedding deploy/configs presets")

add_library(longjump_common STATIC
  config.cpp
  config_files.cpp
  curve_keys.cpp
  curve_socket.cpp
  stop_signal.cpp
  envelope.cpp
  genome.cpp
  json_log_line.cpp
  logging.cpp
  open_file_limit.cpp
  status_line.cpp
  problem_info.cpp
  protobuf_log.cpp
  socket_events.cpp
  storage_reader.cpp
  ${presets_cpp})
target_include_directories(longjump_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_common PUBLIC longjump_proto cppzmq spdlog::spdlog PkgConfig::SODIUM
  nlohmann_json::nlohmann_json Threads::Threads)
longjump_target_warnings(longjump_common)
