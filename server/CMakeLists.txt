# kerf-server: the gRPC job service, its SQLite queue and result store, the worker pool.
add_subdirectory(store)
