add_subdirectory(common)
add_subdirectory(dds)
add_subdirectory(server)
add_subdirectory(client)
