# The `volren` command-line tool: render scene files, generate the case-study phantom.
find_package(CLI11 REQUIRED)

add_executable(volren_cli main.cpp commands_io.cpp render_command.cpp terminal.cpp)
set_target_properties(volren_cli PROPERTIES OUTPUT_NAME volren)
target_compile_options(volren_cli PRIVATE ${VOLREN_WARNINGS})
target_compile_definitions(volren_cli PRIVATE VOLREN_VERSION="${PROJECT_VERSION}")
target_link_libraries(volren_cli PRIVATE volren::volren CLI11::CLI11)
