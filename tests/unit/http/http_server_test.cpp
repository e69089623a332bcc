// The gateway's HTTP server over real loopback sockets: answers, refusals, the head's deadline,
// the connection caps (in all, per client, for streams), request bodies, and a stop that ends
// open streams.
#include "http/http_server.h"
#include "http_test_support.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace kerf::server::http {
namespace {

using namespace testing_support;

std::string read_to_end(int fd) {
  std::string out;
  char buffer[4096];
  for (ssize_t got; (got = recv(fd, buffer, sizeof buffer, 0)) > 0;) out.append(buffer, static_cast<std::size_t>(got));
  return out;
}

// Sends `bytes`, then reads the whole answer (the server closes after one).
std::string exchange(int port, const std::string& bytes) {
  const int fd = connect_to(port);
  send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  std::string answer = read_to_end(fd);
  close(fd);
  return answer;
}

void send_all(int fd, const std::string& bytes) { send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL); }




// Answers with the client's address as the server saw it.
void peer(const Request& request, Connection& connection) {
  send_response(connection, request, 200, "text/plain", request.peer);
}

TEST(HttpServer, AnswersOneRequestAConnectionOnAPortItPicked) {
  Server server("127.0.0.1:0", echo);
  server.start();
  ASSERT_GT(server.port(), 0);
  const std::string answer = exchange(server.port(), "GET /hello%20there HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(status_line(answer), "HTTP/1.1 200 OK");
  EXPECT_NE(answer.find("Content-Length: 16\r\n"), std::string::npos) << answer;
  EXPECT_NE(answer.find("Connection: close\r\n"), std::string::npos) << answer;
  EXPECT_EQ(body_of(answer), "GET /hello there");
  // HEAD: the same head, no body.
  const std::string head = exchange(server.port(), "HEAD /x HTTP/1.1\r\n\r\n");
  EXPECT_EQ(status_line(head), "HTTP/1.1 200 OK");
  EXPECT_NE(head.find("Content-Length: 7\r\n"), std::string::npos) << head;
  EXPECT_EQ(body_of(head), "");
}

// The descriptors this process has open.
int open_descriptors() {
  return static_cast<int>(std::distance(std::filesystem::directory_iterator("/proc/self/fd"),
                                        std::filesystem::directory_iterator{}));
}

TEST(HttpServer, AFinishedConnectionIsClosedWithoutWaitingForTheNext) {
  Server server("127.0.0.1:0", echo);
  server.start();
  const int before = open_descriptors();
  for (int k = 0; k < 5; ++k) EXPECT_EQ(body_of(exchange(server.port(), "GET /x HTTP/1.1\r\n\r\n")), "GET /x");
  // The accept loop wakes every 200 ms: within a second every finished connection is closed.
  int now = open_descriptors();
  for (int wait = 0; wait < 50 && now > before; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    now = open_descriptors();
  }
  EXPECT_EQ(now, before);
}

TEST(HttpServer, RefusesMalformedAndOversizedHeadsAndKeepsServing) {
  Server::Options options;
  options.max_head_bytes = 256;
  Server server("127.0.0.1:0", echo, options);
  server.start();
  const std::string garbage = exchange(server.port(), "\x16\x03\x01 not http at all\r\n\r\n");
  EXPECT_EQ(status_line(garbage), "HTTP/1.1 400 Bad Request");
  EXPECT_NE(body_of(garbage).find("malformed request"), std::string::npos) << garbage;
  const std::string huge = exchange(server.port(), "GET / HTTP/1.1\r\nX: " + std::string(1000, 'a') + "\r\n\r\n");
  EXPECT_EQ(status_line(huge), "HTTP/1.1 431 Request Header Fields Too Large");
  EXPECT_NE(body_of(huge).find("256 bytes"), std::string::npos) << huge;
  // A client that connects and goes without a word costs nothing.
  close(connect_to(server.port()));
  EXPECT_EQ(body_of(exchange(server.port(), "GET /still HTTP/1.1\r\n\r\n")), "GET /still");
}

TEST(HttpServer, AClientThatStopsHalfwayThroughItsHeadTimesOut) {
  Server::Options options;
  options.head_deadline_ms = 200;
  Server server("127.0.0.1:0", echo, options);
  server.start();
  const auto before = std::chrono::steady_clock::now();
  const std::string answer = exchange(server.port(), "GET / HTTP/1.1\r\nHost:");  // and nothing more
  EXPECT_EQ(status_line(answer), "HTTP/1.1 408 Request Timeout");
  EXPECT_NE(body_of(answer).find("did not all come within 200 ms"), std::string::npos) << answer;
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(5));
}

TEST(HttpServer, AClientThatTricklesItsHeadGetsNoMoreTimeThanTheDeadline) {
  Server::Options options;
  options.head_deadline_ms = 1000;
  Server server("127.0.0.1:0", echo, options);
  server.start();
  const int fd = connect_to(server.port());
  const auto before = std::chrono::steady_clock::now();
  // A byte every 200 ms, each well within the deadline, for far longer than it: a deadline that
  // restarted with every byte would let this go on for 8 s, and the head never ends.
  std::atomic<bool> answered{false};
  std::thread trickler([&] {
    const std::string head = "GET / HTTP/1.1\r\nX-Slow: " + std::string(100, 'a');
    for (std::size_t k = 0; k < 40 && !answered; ++k) {
      if (send(fd, head.data() + k % head.size(), 1, MSG_NOSIGNAL) != 1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });
  const std::string answer = read_to_end(fd);
  const auto took = std::chrono::steady_clock::now() - before;
  answered = true;
  trickler.join();
  close(fd);
  EXPECT_EQ(status_line(answer), "HTTP/1.1 408 Request Timeout");
  EXPECT_NE(body_of(answer).find("within 1 s"), std::string::npos) << answer;
  EXPECT_LT(took, std::chrono::seconds(5));
  EXPECT_GE(took, std::chrono::milliseconds(900));  // the deadline, not the first pause
}

// A handler that holds its connection until released, to fill the server.
struct Gate {
  std::mutex mutex;
  std::condition_variable changed;
  int inside = 0;
  bool open = false;

  void handle(const Request& request, Connection& connection) {
    std::unique_lock lock(mutex);
    ++inside;
    changed.notify_all();
    changed.wait(lock, [&] { return open; });
    lock.unlock();
    send_response(connection, request, 200, "text/plain", "done");
  }
  void wait_inside(int n) {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(changed.wait_for(lock, std::chrono::seconds(10), [&] { return inside >= n; }));
  }
  void release() {
    std::lock_guard lock(mutex);
    open = true;
    changed.notify_all();
  }
};

TEST(HttpServer, OneConnectionOverTheCapIsAnswered503AndTheOthersFinish) {
  Gate gate;
  Server::Options options;
  options.max_connections = 2;
  Server server("127.0.0.1:0", [&](const Request& r, Connection& c) { gate.handle(r, c); }, options);
  server.start();
  const int first = connect_to(server.port()), second = connect_to(server.port());
  const std::string request = "GET / HTTP/1.1\r\n\r\n";
  send(first, request.data(), request.size(), MSG_NOSIGNAL);
  send(second, request.data(), request.size(), MSG_NOSIGNAL);
  gate.wait_inside(2);
  const std::string third = exchange(server.port(), request);
  EXPECT_EQ(status_line(third), "HTTP/1.1 503 Service Unavailable");
  EXPECT_NE(body_of(third).find("too many connections"), std::string::npos) << third;
  gate.release();
  EXPECT_EQ(body_of(read_to_end(first)), "done");
  EXPECT_EQ(body_of(read_to_end(second)), "done");
  close(first);
  close(second);
}

TEST(HttpServer, StopEndsAStreamThatWouldOtherwiseRunForever) {
  std::atomic<bool> streaming{false}, saw_stop{false};
  Server server("127.0.0.1:0", [&](const Request&, Connection& c) {
    c.write(response_head(200, "text/event-stream", -1));
    streaming = true;
    while (!c.stopping()) {
      c.write(": tick\n\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    saw_stop = true;
  });
  server.start();
  const int fd = connect_to(server.port());
  send(fd, "GET /events HTTP/1.1\r\n\r\n", 24, MSG_NOSIGNAL);
  while (!streaming) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  server.stop();  // returns only once the handler has returned
  EXPECT_TRUE(saw_stop);
  const std::string answer = read_to_end(fd);  // the stream, then the end of the connection
  EXPECT_EQ(status_line(answer), "HTTP/1.1 200 OK");
  EXPECT_NE(answer.find(": tick\n\n"), std::string::npos);
  close(fd);
  // Stopped: nobody answers any more.
  EXPECT_THROW(connect_to(server.port()), std::runtime_error);
}

TEST(HttpServer, TheHandlerIsToldTheClientsAddress) {
  Server server("127.0.0.1:0", peer);
  server.start();
  EXPECT_EQ(body_of(exchange(server.port(), "GET / HTTP/1.1\r\n\r\n")), "127.0.0.1");
  const int fd = connect_to(server.port(), "127.0.0.2");
  send_all(fd, "GET / HTTP/1.1\r\n\r\n");
  EXPECT_EQ(body_of(read_to_end(fd)), "127.0.0.2");
  close(fd);
}

TEST(HttpServer, AnIpv6ClientsAddressIsInBrackets) {
  std::unique_ptr<Server> server;
  try {
    server = std::make_unique<Server>("[::1]:0", peer);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "no IPv6 loopback here: " << e.what();
  }
  server->start();
  const int fd = socket(AF_INET6, SOCK_STREAM, 0);
  sockaddr_in6 address{};
  address.sin6_family = AF_INET6;
  address.sin6_port = htons(static_cast<uint16_t>(server->port()));
  address.sin6_addr = in6addr_loopback;
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  timeval tv{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  send_all(fd, "GET / HTTP/1.1\r\n\r\n");
  EXPECT_EQ(body_of(read_to_end(fd)), "[::1]");
  close(fd);
}

TEST(HttpServer, OneConnectionOverTheCapOfOneAddressIsAnswered503AndAnotherAddressGetsThrough) {
  Gate gate;
  std::mutex peers_mutex;
  std::vector<std::string> peers;
  Server::Options options;
  options.max_connections_per_client = 2;
  Server server("127.0.0.1:0", [&](const Request& r, Connection& c) {
    {
      std::lock_guard lock(peers_mutex);
      peers.push_back(r.peer);
    }
    gate.handle(r, c);
  }, options);
  server.start();
  const std::string request = "GET / HTTP/1.1\r\n\r\n";
  // Up to the cap, a client's connections are all served.
  const int first = connect_to(server.port()), second = connect_to(server.port());
  send_all(first, request);
  send_all(second, request);
  gate.wait_inside(2);
  // One more from the same address is refused, saying why...
  const std::string third = exchange(server.port(), request);
  EXPECT_EQ(status_line(third), "HTTP/1.1 503 Service Unavailable");
  EXPECT_NE(body_of(third).find("too many connections from 127.0.0.1: at most 2"), std::string::npos) << third;
  // ... while another address gets through.
  const int other = connect_to(server.port(), "127.0.0.2");
  send_all(other, request);
  gate.wait_inside(3);
  gate.release();
  for (const int fd : {first, second, other}) {
    EXPECT_EQ(body_of(read_to_end(fd)), "done");
    close(fd);
  }
  {
    std::lock_guard lock(peers_mutex);
    EXPECT_EQ(std::count(peers.begin(), peers.end(), "127.0.0.2"), 1);
    EXPECT_EQ(std::count(peers.begin(), peers.end(), "127.0.0.1"), 2);
  }
  // Once they have ended, the address is under its cap again.
  std::string again;
  for (int wait = 0; wait < 50; ++wait) {
    again = exchange(server.port(), request);
    if (status_line(again) == "HTTP/1.1 200 OK") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(status_line(again), "HTTP/1.1 200 OK") << again;
}

// Streams /events until the server stops or the client goes, if it may stream at all; echoes
// anything else.
struct Streamer {
  std::atomic<int> streaming{0};

  void handle(const Request& request, Connection& connection) {
    if (request.path != "/events") return echo(request, connection);
    if (!connection.begin_stream()) {
      send_response(connection, request, 503, "application/json", error_json("too many streams"));
      return;
    }
    connection.write(response_head(200, "text/event-stream", -1));
    ++streaming;
    while (!connection.stopping() && connection.write(": tick\n\n")) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    --streaming;
  }
  void wait_streaming(int n) {
    for (int wait = 0; wait < 500 && streaming < n; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(streaming, n);
  }
};

TEST(HttpServer, StreamsAreCappedApartSoThatAPageLoadStillGetsThrough) {
  Streamer streamer;
  Server::Options options;
  options.max_connections = 4;
  options.max_streams = 2;
  Server server("127.0.0.1:0", [&](const Request& r, Connection& c) { streamer.handle(r, c); }, options);
  server.start();
  const std::string events = "GET /events HTTP/1.1\r\n\r\n";
  const int first = connect_to(server.port()), second = connect_to(server.port());
  send_all(first, events);
  send_all(second, events);
  streamer.wait_streaming(2);
  // A third stream is refused by the handler, with the connections not yet all taken...
  const std::string third = exchange(server.port(), events);
  EXPECT_EQ(status_line(third), "HTTP/1.1 503 Service Unavailable");
  EXPECT_NE(body_of(third).find("too many streams"), std::string::npos) << third;
  // ... and a page load gets through.
  EXPECT_EQ(body_of(exchange(server.port(), "GET /page HTTP/1.1\r\n\r\n")), "GET /page");
  // A stream that ends gives its slot back.
  close(first);
  std::string again;
  int fd = -1;
  for (int wait = 0; wait < 100; ++wait) {
    fd = connect_to(server.port());
    send_all(fd, events);
    char head[64] = "";
    const ssize_t got = recv(fd, head, sizeof head - 1, 0);
    again.assign(head, got > 0 ? static_cast<std::size_t>(got) : 0);
    if (again.rfind("HTTP/1.1 200 OK", 0) == 0) break;
    close(fd);
    fd = -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(again.rfind("HTTP/1.1 200 OK", 0), 0u) << again;
  streamer.wait_streaming(2);
  server.stop();  // ends both streams
  EXPECT_EQ(streamer.streaming, 0);
  close(second);
  if (fd >= 0) close(fd);
}

TEST(HttpServer, TheStreamCapAlwaysLeavesAConnectionForAPage) {
  Streamer streamer;
  Server::Options options;
  options.max_connections = 2;  // and max_streams the default, 32
  Server server("127.0.0.1:0", [&](const Request& r, Connection& c) { streamer.handle(r, c); }, options);
  server.start();
  const int first = connect_to(server.port());
  send_all(first, "GET /events HTTP/1.1\r\n\r\n");
  streamer.wait_streaming(1);
  const std::string second = exchange(server.port(), "GET /events HTTP/1.1\r\n\r\n");
  EXPECT_EQ(status_line(second), "HTTP/1.1 503 Service Unavailable") << second;
  // The refused stream's connection is counted until its thread has ended, a moment after its
  // answer was read: a page may have to ask again once, but it gets through while the stream
  // still holds its connection.
  std::string page;
  for (int attempt = 0; attempt < 100; ++attempt) {
    page = exchange(server.port(), "GET /page HTTP/1.1\r\n\r\n");
    if (page.find("too many connections") == std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(body_of(page), "GET /page");
  server.stop();
  close(first);
}

TEST(HttpServer, APostsBodyIsReadToItsContentLength) {
  Server server("127.0.0.1:0", echo);
  server.start();
  EXPECT_EQ(body_of(exchange(server.port(), "POST /sign-in HTTP/1.1\r\nContent-Length: 11\r\n\r\nhello there")),
            "POST /sign-in hello there");
  // Sent apart from its head, in pieces; and what follows the body is not the body.
  const int fd = connect_to(server.port());
  send_all(fd, "POST /x HTTP/1.1\r\nContent-Length: 6\r\n\r\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  send_all(fd, "abc");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  send_all(fd, "defGET / HTTP/1.1\r\n\r\n");
  EXPECT_EQ(body_of(read_to_end(fd)), "POST /x abcdef");
  close(fd);
  // An empty body, and a GET without one, as before.
  EXPECT_EQ(body_of(exchange(server.port(), "POST /x HTTP/1.1\r\nContent-Length: 0\r\n\r\n")), "POST /x");
  EXPECT_EQ(body_of(exchange(server.port(), "GET /x HTTP/1.1\r\n\r\n")), "GET /x");
}

TEST(HttpServer, AClientThatAsksToContinueIsToldToBeforeItSendsItsBody) {
  Server server("127.0.0.1:0", echo);
  server.start();
  const int fd = connect_to(server.port());
  send_all(fd, "POST /x HTTP/1.1\r\nContent-Length: 4\r\nExpect: 100-continue\r\n\r\n");
  char interim[64] = "";
  const ssize_t got = recv(fd, interim, sizeof interim - 1, 0);
  EXPECT_EQ(std::string(interim, got > 0 ? static_cast<std::size_t>(got) : 0), "HTTP/1.1 100 Continue\r\n\r\n");
  send_all(fd, "body");
  const std::string answer = read_to_end(fd);
  EXPECT_EQ(status_line(answer), "HTTP/1.1 200 OK");
  EXPECT_EQ(body_of(answer), "POST /x body");
  close(fd);
}

TEST(HttpServer, ABodyItCannotTakeIsRefusedWithTheStatusThatSaysWhy) {
  Server::Options options;
  options.max_body_bytes = 100;
  options.head_deadline_ms = 500;
  Server server("127.0.0.1:0", echo, options);
  server.start();
  const struct {
    std::string request, status, why;
  } cases[] = {
      {"POST /x HTTP/1.1\r\nContent-Length: 101\r\n\r\n", "413 Payload Too Large", "over 100 bytes"},
      {"POST /x HTTP/1.1\r\n\r\n", "411 Length Required", "Content-Length"},
      {"POST /x HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n", "501 Not Implemented",
       "Transfer-Encoding is not supported"},
      {"POST /x HTTP/1.1\r\nContent-Length: ten\r\n\r\n", "400 Bad Request", "not a number"},
      {"POST /x HTTP/1.1\r\nContent-Length: 3\r\nContent-Length: 4\r\n\r\nabcd", "400 Bad Request",
       "two different"},
      // A body that stops short of its length runs into the same deadline as the head.
      {"POST /x HTTP/1.1\r\nContent-Length: 10\r\n\r\nabc", "408 Request Timeout",
       "the request body did not all come within 500 ms"},
  };
  for (const auto& c : cases) {
    const std::string answer = exchange(server.port(), c.request);
    EXPECT_EQ(status_line(answer), "HTTP/1.1 " + c.status) << c.request;
    EXPECT_NE(body_of(answer).find(c.why), std::string::npos) << c.request << answer;
  }
  EXPECT_EQ(body_of(exchange(server.port(), "POST /x HTTP/1.1\r\nContent-Length: 100\r\n\r\n" + std::string(100, 'b'))),
            "POST /x " + std::string(100, 'b'));
}

TEST(HttpServer, AnAddressItCannotListenOnIsAnErrorNamingIt) {
  Server taken("127.0.0.1:0", echo);
  const std::string busy = "127.0.0.1:" + std::to_string(taken.port());
  for (const std::string& bad : {std::string("nonsense"), std::string("127.0.0.1:"), std::string("256.1.1.1:80"), busy}) {
    try {
      Server server(bad, echo);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("--http " + bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace kerf::server::http
