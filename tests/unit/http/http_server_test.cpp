// The gateway's HTTP server over real loopback sockets: answers, refusals, timeouts, the
// connection cap, and a stop that ends open streams.
#include "http/http_server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace kerf::server::http {
namespace {

// A client socket connected to 127.0.0.1:port.
int connect_to(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(fd);
    throw std::runtime_error("cannot connect");
  }
  timeval tv{10, 0};  // a test that hangs fails instead
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}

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

std::string status_line(const std::string& answer) { return answer.substr(0, answer.find("\r\n")); }

std::string body_of(const std::string& answer) {
  const std::size_t at = answer.find("\r\n\r\n");
  return at == std::string::npos ? "" : answer.substr(at + 4);
}

void echo(const Request& request, Connection& connection) {
  send_response(connection, request, 200, "text/plain", request.method + " " + request.path);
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
  options.read_timeout_ms = 200;
  Server server("127.0.0.1:0", echo, options);
  server.start();
  const auto before = std::chrono::steady_clock::now();
  const std::string answer = exchange(server.port(), "GET / HTTP/1.1\r\nHost:");  // and nothing more
  EXPECT_EQ(status_line(answer), "HTTP/1.1 408 Request Timeout");
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(5));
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
