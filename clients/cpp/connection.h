// The channel to kerf-server. Connecting waits a short while (kConnectTimeout) for the
// server, so that an absent one gives one clear UNAVAILABLE line and exit 4 rather than a
// hang; unary calls carry a deadline, the long streams (Watch, DownloadArtifact) none.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>

#include "kerf/v1/service.grpc.pb.h"
#include "options.h"

namespace kerf::client {

inline constexpr std::chrono::seconds kConnectTimeout{5};
inline constexpr std::chrono::seconds kUnaryDeadline{30};

struct Connection {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<kerf::v1::JobService::Stub> stub;
};

// Opens a channel to the command's server (HOST:PORT, or any gRPC target), with its token and
// CA (kerf/channel/channel.h), and waits for it. UNAVAILABLE, naming the server, when it does
// not connect within kConnectTimeout; INVALID_ARGUMENT naming a token or CA file that cannot be
// read.
grpc::Status connect(const Command& command, Connection& connection);

// Sets the deadline of a unary call.
void set_unary_deadline(grpc::ClientContext& context);

}  // namespace kerf::client
