# Clients of kerf-server. They depend on the service definition (proto/) only, never on the
# engine or the server.
add_subdirectory(cpp)
