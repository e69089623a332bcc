// The token file and the access rules: who may do what, and what a bad file says.
#include "access/access.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "access/loopback.h"

namespace kerf::server {
namespace {

constexpr char kFile[] =
    "# lab tokens\n"
    "alice  submit  alice-token-0123456789\n"
    "\n"
    "viewer read    viewer-token-012345678   # read only\n"
    "rack-1 worker  worker-token-012345678\n";

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Access, WithoutATokenFileEveryCallerMayDoEverything) {
  const Access open;
  EXPECT_TRUE(open.open());
  for (const Permission p : {Permission::kRead, Permission::kSubmit, Permission::kLease}) {
    const AccessDecision d = open.decide("", p);
    EXPECT_EQ(d.refusal, Refusal::kNone);
    EXPECT_EQ(d.caller.role, Role::kOpen);
  }
  EXPECT_TRUE(Caller{}.may_cancel_job_of("alice"));
}

TEST(Access, EachRoleMayDoItsOwnAndNothingMore) {
  const Access access = Access::from_text(kFile, "tokens");
  EXPECT_FALSE(access.open());
  EXPECT_EQ(access.token_count(), 3u);
  struct Case {
    const char* token;
    Permission permission;
    Refusal expected;
  };
  const Case cases[] = {
      {"alice-token-0123456789", Permission::kRead, Refusal::kNone},
      {"alice-token-0123456789", Permission::kSubmit, Refusal::kNone},
      {"alice-token-0123456789", Permission::kLease, Refusal::kForbidden},  // a client cannot lease
      {"viewer-token-012345678", Permission::kRead, Refusal::kNone},
      {"viewer-token-012345678", Permission::kSubmit, Refusal::kForbidden},
      {"viewer-token-012345678", Permission::kLease, Refusal::kForbidden},
      {"worker-token-012345678", Permission::kLease, Refusal::kNone},
      {"worker-token-012345678", Permission::kRead, Refusal::kForbidden},  // nor a worker read
      {"worker-token-012345678", Permission::kSubmit, Refusal::kForbidden},
  };
  for (const Case& c : cases) {
    const AccessDecision d = access.decide(std::string("Bearer ") + c.token, c.permission);
    EXPECT_EQ(d.refusal, c.expected) << c.token << " " << static_cast<int>(c.permission);
  }
  const AccessDecision alice = access.decide("Bearer alice-token-0123456789", Permission::kSubmit);
  EXPECT_EQ(alice.caller.name, "alice");
  EXPECT_EQ(alice.caller.role, Role::kSubmit);
  const AccessDecision viewer = access.decide("Bearer viewer-token-012345678", Permission::kSubmit);
  EXPECT_NE(viewer.message.find("'viewer' has the role read"), std::string::npos) << viewer.message;
}

TEST(Access, AMissingMalformedOrUnknownTokenIsRefusedWithoutEchoingIt) {
  const Access access = Access::from_text(kFile, "tokens");
  EXPECT_EQ(access.decide("", Permission::kRead).refusal, Refusal::kNoToken);
  EXPECT_EQ(access.decide("alice-token-0123456789", Permission::kRead).refusal, Refusal::kNoToken);  // no scheme
  EXPECT_EQ(access.decide("Basic alice-token-0123456789", Permission::kRead).refusal, Refusal::kNoToken);
  EXPECT_EQ(access.decide("Bearer ", Permission::kRead).refusal, Refusal::kNoToken);
  const AccessDecision guess = access.decide("Bearer alice-token-0123456788", Permission::kRead);
  EXPECT_EQ(guess.refusal, Refusal::kUnknownToken);
  EXPECT_EQ(guess.message.find("0123456788"), std::string::npos) << guess.message;
  // A prefix or an extension of a good token is another token.
  EXPECT_EQ(access.decide("Bearer alice-token-012345678", Permission::kRead).refusal, Refusal::kUnknownToken);
  EXPECT_EQ(access.decide("Bearer alice-token-01234567890", Permission::kRead).refusal, Refusal::kUnknownToken);
  EXPECT_FALSE(access.caller_of_token("nobody-at-all-0123456"));
  EXPECT_EQ(access.caller_of_token("viewer-token-012345678")->name, "viewer");
}

TEST(Access, ASubmitTokenCancelsItsOwnJobsAndThoseWithoutAnOwner) {
  const Caller alice{"alice", Role::kSubmit};
  EXPECT_TRUE(alice.may_cancel_job_of("alice"));
  EXPECT_FALSE(alice.may_cancel_job_of("bob"));
  EXPECT_TRUE(alice.may_cancel_job_of(""));  // submitted while the server had no tokens
}

TEST(Access, ABadFileIsRefusedNamingTheLineAndNeverTheToken) {
  const auto refused = [](const std::string& text) {
    return message_of([&] { Access::from_text(text, "tokens"); });
  };
  EXPECT_NE(refused("alice submit\n").find("tokens:1: expected three fields"), std::string::npos);
  EXPECT_NE(refused("# c\nalice admin alice-token-0123456789\n").find("tokens:2: role 'admin'"), std::string::npos);
  const std::string short_token = refused("alice submit short-secret\n");
  EXPECT_NE(short_token.find("at least 16"), std::string::npos) << short_token;
  EXPECT_EQ(short_token.find("short-secret"), std::string::npos) << short_token;
  const std::string twice = refused("alice submit same-token-0123456789\nbob read same-token-0123456789\n");
  EXPECT_NE(twice.find("tokens:2: this token is also alice's"), std::string::npos) << twice;
  EXPECT_EQ(twice.find("same-token"), std::string::npos) << twice;
  EXPECT_NE(refused("al/ice submit alice-token-0123456789\n").find("the name"), std::string::npos);
  EXPECT_NE(refused("alice submit alice;token-0123456789\n").find("visible ASCII"), std::string::npos);
  EXPECT_NE(refused("alice submit a b c\n").find("three fields"), std::string::npos);
  EXPECT_NE(refused("# nothing\n\n").find("no tokens"), std::string::npos);
}

TEST(Access, ATokenFileEveryUserCanReadIsRefused) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("kerf-access-test-" + std::to_string(getpid()));
  std::ofstream(path) << kFile;
  ::chmod(path.c_str(), 0644);
  EXPECT_NE(message_of([&] { Access::from_file(path); }).find("chmod 600"), std::string::npos);
  ::chmod(path.c_str(), 0640);
  EXPECT_EQ(Access::from_file(path).token_count(), 3u);
  std::filesystem::remove(path);
  EXPECT_NE(message_of([&] { Access::from_file(path); }).find("cannot read it"), std::string::npos);
}

TEST(Loopback, OnlyAddressesOfThisMachineCount) {
  EXPECT_TRUE(is_loopback_listen_address("127.0.0.1:50051"));
  EXPECT_TRUE(is_loopback_listen_address("127.3.2.1:0"));
  EXPECT_TRUE(is_loopback_listen_address("[::1]:50051"));
  EXPECT_TRUE(is_loopback_listen_address("localhost:8080"));
  EXPECT_FALSE(is_loopback_listen_address("0.0.0.0:50051"));
  EXPECT_FALSE(is_loopback_listen_address(":50051"));  // every address
  EXPECT_FALSE(is_loopback_listen_address("[::]:50051"));
  EXPECT_FALSE(is_loopback_listen_address("10.0.0.5:50051"));
  EXPECT_FALSE(is_loopback_listen_address("kerf.lab.example:50051"));
  EXPECT_FALSE(is_loopback_listen_address("128.0.0.1:50051"));
}

}  // namespace
}  // namespace kerf::server
