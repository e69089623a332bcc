// Feeds a client's page token (QueryResults' and List's page_token) to the store's decoders:
// decode_page_token and decode_job_page_token.
//
// A bug: a crash, undefined behaviour, a hang, or an exception other than QueryError escaping;
// and a token that decodes but is not what the encoder writes for the position it decodes to
// (the token is the key of a keyset page: two spellings of one position would be two tokens
// for one page, and one the server never gave).
#include <cstddef>
#include <cstdint>
#include <string>

#include "store/page_token.h"
#include "store/store.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string token(reinterpret_cast<const char*>(data), size);
  try {
    const kerf::store::PagePosition position = kerf::store::decode_page_token(token);
    if (kerf::store::encode_page_token(position) != token) __builtin_trap();
  } catch (const kerf::store::QueryError&) {
  }
  try {
    const std::int64_t seq = kerf::store::decode_job_page_token(token);
    if (seq < 0 || kerf::store::encode_job_page_token(seq) != token) __builtin_trap();
  } catch (const kerf::store::QueryError&) {
  }
  return 0;
}
