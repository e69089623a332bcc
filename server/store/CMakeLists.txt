# kerf_store: the server's SQLite database (job queue and result store) and the result-cache
# key (SHA-256 by OpenSSL's libcrypto). SQLite and OpenSSL stay PRIVATE: store.h only
# forward-declares sqlite3, sha256.h names no OpenSSL type.
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

add_library(kerf_store STATIC
  sha256.cpp
  cache_key.cpp
  store.cpp
  # Internal to the library (no header of theirs is included by store.h):
  sqlite_statement.cpp  # RAII prepared statements and transactions, the StoreError text
  schema.cpp            # connection PRAGMAs and the migration steps
  result_columns.cpp    # queryable result columns: field name, column name, value
  page_token.cpp        # where the next page of a query starts
)
target_include_directories(kerf_store PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(kerf_store PUBLIC kerf_service_proto kerf_spec kerf_proto_json
                      PRIVATE SQLite::SQLite3 OpenSSL::Crypto kerf_options)
