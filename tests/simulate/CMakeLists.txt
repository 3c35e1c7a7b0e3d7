# Reads back the .vtp / .pvd files with a Debian-packaged XML parser (deploy/install-deps.sh).
find_package(LibXml2 REQUIRED)
longjump_test(test_simulate_command LABEL integration
  SOURCES test_simulate_command.cpp vtk_xml_reader.cpp
  LIBS longjump_common LibXml2::LibXml2 nlohmann_json::nlohmann_json)
target_compile_definitions(test_simulate_command PRIVATE LONGJUMP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_simulate_command longjump-worker)
