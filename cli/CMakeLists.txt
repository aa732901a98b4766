add_executable(flatcut main.cpp info_command.cpp mesh_arguments.cpp)
target_link_libraries(flatcut PRIVATE flatcut_core flatcut_codec flatcut_warnings)
