// Where the next page of a QueryResults answer starts. Results are listed newest first, ties
// in hash order, so the last row's (finished_unix_s, hash) says where a page ended: the next
// one is the rows after it in that order (keyset paging, so a result stored between two
// requests neither repeats a row nor skips one). The token is that key, written exactly:
// "r1.<the double's 16 hex digits>.<hash>". Clients treat it as opaque.
#pragma once

#include <cstdint>
#include <string>

namespace kerf::store {

struct PagePosition {
  double finished_unix_s = 0.0;
  std::string hash;
};

std::string encode_page_token(const PagePosition& last_row);
// Throws QueryError, naming page_token and its value, for anything encode did not write.
PagePosition decode_page_token(const std::string& token);

// The same for List, whose jobs are listed newest first by their submission number (the jobs
// table's seq, unique): "j1.<the last job's seq>".
std::string encode_job_page_token(std::int64_t last_seq);
std::int64_t decode_job_page_token(const std::string& token);

}  // namespace kerf::store
