// The gateway's request parser: what it accepts, and every way a request head is refused.
#include "http/http_request.h"

#include <gtest/gtest.h>

#include <string>

namespace kerf::server::http {
namespace {

TEST(HttpRequest, ParsesTheRequestLineHeadersAndQuery) {
  const std::string head =
      "GET /api/jobs?state=RUNNING&state=QUEUED&label=study%3Dspeed&empty=&flag HTTP/1.1\r\n"
      "Host: 127.0.0.1:8080\r\nAccept:  text/event-stream \r\nX-Twice: 1\r\nx-twice: 2\r\n\r\nrest";
  const ParseResult r = parse_request(head);
  ASSERT_EQ(r.status, ParseStatus::kComplete) << r.error;
  EXPECT_EQ(r.head_bytes, head.size() - 4);  // the body is not the head's
  EXPECT_EQ(r.request.method, "GET");
  EXPECT_EQ(r.request.path, "/api/jobs");
  EXPECT_EQ(r.request.query_values("state"), (std::vector<std::string>{"RUNNING", "QUEUED"}));
  EXPECT_EQ(r.request.query_values("label"), (std::vector<std::string>{"study=speed"}));
  EXPECT_EQ(r.request.query_values("empty"), (std::vector<std::string>{""}));
  EXPECT_EQ(r.request.query_values("flag"), (std::vector<std::string>{""}));
  EXPECT_TRUE(r.request.query_values("absent").empty());
  EXPECT_EQ(r.request.headers.at("host"), "127.0.0.1:8080");
  EXPECT_EQ(r.request.headers.at("accept"), "text/event-stream");  // trimmed
  EXPECT_EQ(r.request.headers.at("x-twice"), "2");  // names in lower case, the last kept
}

TEST(HttpRequest, IsIncompleteUntilTheBlankLineAndTakesBareLineFeeds) {
  EXPECT_EQ(parse_request("").status, ParseStatus::kIncomplete);
  EXPECT_EQ(parse_request("GET / HTTP/1.1\r\nHost: x\r\n").status, ParseStatus::kIncomplete);
  const std::string head = "HEAD /healthz HTTP/1.0\nHost: x\n\n";
  const ParseResult lf = parse_request(head);
  ASSERT_EQ(lf.status, ParseStatus::kComplete) << lf.error;
  EXPECT_EQ(lf.request.method, "HEAD");
  EXPECT_EQ(lf.request.path, "/healthz");
  EXPECT_EQ(lf.head_bytes, head.size());
}

TEST(HttpRequest, DecodesPercentEscapesInThePathAndPlusOnlyInTheQuery) {
  const ParseResult r = parse_request("GET /a%2Fb+c/%41?q=x+y%2Bz HTTP/1.1\r\n\r\n");
  ASSERT_EQ(r.status, ParseStatus::kComplete) << r.error;
  EXPECT_EQ(r.request.path, "/a/b+c/A");
  EXPECT_EQ(r.request.query_values("q"), (std::vector<std::string>{"x y+z"}));
  std::string out;
  EXPECT_FALSE(percent_decode("%00", false, out));  // no NUL smuggled into a job id
  EXPECT_FALSE(percent_decode("%4", false, out));
  EXPECT_FALSE(percent_decode("%", false, out));
  EXPECT_FALSE(percent_decode("%g0", false, out));
  EXPECT_TRUE(percent_decode("%e2%82%ac", false, out));
  EXPECT_EQ(out, "\xe2\x82\xac");
}

// A NUL byte sent as it is in the target (found by tests/fuzz/fuzz_http_request): refused like
// "%00", in the path and in the query, so that no decoded path or value holds one.
TEST(HttpRequest, RefusesARawNulInThePathOrTheQuery) {
  using namespace std::string_literals;
  std::string out;
  EXPECT_FALSE(percent_decode("job-1\0x"s, false, out));
  EXPECT_FALSE(percent_decode("a\0"s, true, out));
  const ParseResult path = parse_request("GET /api/jobs/job-1\0x HTTP/1.1\r\n\r\n"s);
  EXPECT_EQ(path.status, ParseStatus::kBad);
  EXPECT_NE(path.error.find("NUL"), std::string::npos) << path.error;
  const ParseResult query = parse_request("GET /api/jobs?state=RUNNING&pag\0e_size=20 HTTP/1.1\r\nHost: x\r\n\r\n"s);
  EXPECT_EQ(query.status, ParseStatus::kBad);
  EXPECT_NE(query.error.find("NUL"), std::string::npos) << query.error;
}

TEST(HttpRequest, RefusesWhatIsNotAnHttp1RequestSayingWhy) {
  const std::pair<std::string, std::string> cases[] = {
      {"GET\r\n\r\n", "request line"},
      {"GET / HTTP/1.1 extra\r\n\r\n", "request line"},
      {"GET / HTTP/2\r\n\r\n", "version"},
      {"get / HTTP/1.1\r\n\r\n", "method"},
      {"G3T / HTTP/1.1\r\n\r\n", "method"},
      {"GET api/jobs HTTP/1.1\r\n\r\n", "target"},
      {"GET /%zz HTTP/1.1\r\n\r\n", "path"},
      {"GET /?a=%4 HTTP/1.1\r\n\r\n", "query"},
      {"GET / HTTP/1.1\r\nno colon here\r\n\r\n", "header"},
      {"GET / HTTP/1.1\r\n: empty name\r\n\r\n", "header"},
      {"GET / HTTP/1.1\r\nBad Name: x\r\n\r\n", "header name"},
  };
  for (const auto& [head, why] : cases) {
    const ParseResult r = parse_request(head);
    EXPECT_EQ(r.status, ParseStatus::kBad) << head;
    EXPECT_NE(r.error.find(why), std::string::npos) << head << ": " << r.error;
  }
}

TEST(HttpRequest, AHeadOverTheLimitIsTooLargeWhetherOrNotItHasEnded) {
  const std::string endless = "GET / HTTP/1.1\r\nX-Long: " + std::string(200, 'a');
  EXPECT_EQ(parse_request(endless, 100).status, ParseStatus::kTooLarge);
  EXPECT_EQ(parse_request(endless + "\r\n\r\n", 100).status, ParseStatus::kTooLarge);
  EXPECT_EQ(parse_request(endless + "\r\n\r\n", 1000).status, ParseStatus::kComplete);
  EXPECT_EQ(parse_request(endless, 1000).status, ParseStatus::kIncomplete);
}

// The head of `method` with the given header lines (each ending in CRLF), parsed.
Request request_with(const std::string& method, const std::string& headers) {
  std::string head = method;
  head.append(" /api/x HTTP/1.1\r\n").append(headers).append("\r\n");
  ParseResult r = parse_request(head);
  EXPECT_EQ(r.status, ParseStatus::kComplete) << head << r.error;
  return r.request;
}

TEST(HttpRequest, ABodyIsAsLongAsItsContentLengthWithinTheCap) {
  EXPECT_EQ(body_size(request_with("POST", "Content-Length: 12\r\n"), 100).bytes, 12u);
  EXPECT_EQ(body_size(request_with("POST", "Content-Length: 12\r\n"), 100).status, 0);
  EXPECT_EQ(body_size(request_with("POST", "Content-Length: 0\r\n"), 100).bytes, 0u);
  EXPECT_EQ(body_size(request_with("POST", "Content-Length: 100\r\n"), 100).status, 0);  // the cap itself
  // The same value twice, as two headers or a list, is one length.
  const Request twice = request_with("POST", "Content-Length: 7\r\ncontent-length: 7\r\n");
  EXPECT_EQ(twice.headers.at("content-length"), "7, 7");
  EXPECT_EQ(body_size(twice, 100).bytes, 7u);
  EXPECT_EQ(body_size(request_with("POST", "Content-Length: 007, 7\r\n"), 100).status, 400);
  // GET and HEAD without one have no body, and need none.
  EXPECT_EQ(body_size(request_with("GET", ""), 100).status, 0);
  EXPECT_EQ(body_size(request_with("GET", ""), 100).bytes, 0u);
  EXPECT_EQ(body_size(request_with("HEAD", ""), 100).status, 0);
}

TEST(HttpRequest, ABodyWithoutAUsableLengthIsRefusedWithItsStatusAndWhy) {
  const struct {
    std::string method, headers;
    int status;
    std::string why;
  } cases[] = {
      {"POST", "", 411, "POST needs a Content-Length"},
      {"PUT", "", 411, "PUT needs a Content-Length"},
      {"POST", "Content-Length: 101\r\n", 413, "over 100 bytes"},
      {"POST", "Content-Length: 99999999999999999999999\r\n", 413, "over 100 bytes"},
      {"POST", "Transfer-Encoding: chunked\r\n", 501, "Transfer-Encoding is not supported"},
      {"POST", "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n", 501, "Transfer-Encoding"},
      {"POST", "Content-Length: five\r\n", 400, "not a number"},
      {"POST", "Content-Length: -5\r\n", 400, "not a number"},
      {"POST", "Content-Length: 5 5\r\n", 400, "not a number"},
      {"POST", "Content-Length:\r\n", 400, "not a number"},
      {"POST", "Content-Length: 5,\r\n", 400, "not a number"},
      {"POST", "Content-Length: 5\r\nContent-Length: 6\r\n", 400, "two different"},
      {"GET", "Content-Length: 5, 6\r\n", 400, "two different"},
  };
  for (const auto& c : cases) {
    const BodySize size = body_size(request_with(c.method, c.headers), 100);
    EXPECT_EQ(size.status, c.status) << c.method << " " << c.headers;
    EXPECT_NE(size.error.find(c.why), std::string::npos) << c.headers << ": " << size.error;
  }
}

}  // namespace
}  // namespace kerf::server::http
