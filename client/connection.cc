#include "client/connection.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <google/protobuf/unknown_field_set.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/client_interceptor.h>

#include "grpc/health/v1/health.grpc.pb.h"
#include "wheelwear/version.h"

namespace wheelwear::client {
namespace {

std::chrono::system_clock::time_point Deadline(std::chrono::milliseconds timeout) {
  return std::chrono::system_clock::now() + timeout;
}

// Field numbers of grpc.reflection.v1alpha (reflection.proto).
constexpr int kRequestListServices = 7;         // ServerReflectionRequest.list_services
constexpr int kResponseListServices = 6;        // ServerReflectionResponse.list_services_response
constexpr int kResponseError = 7;               // ServerReflectionResponse.error_response
constexpr int kListServiceResponseService = 1;  // ListServiceResponse.service
constexpr int kServiceResponseName = 1;         // ServiceResponse.name
constexpr int kErrorResponseMessage = 2;        // ErrorResponse.error_message

}  // namespace

bool DaemonNamed(const std::optional<std::string>& flag) {
  const char* env = std::getenv("WHEELWEAR_SERVER");
  return flag.has_value() || (env != nullptr && *env != '\0');
}

std::string ResolveServerAddress(const std::optional<std::string>& flag) {
  if (flag && !flag->empty()) return *flag;
  if (const char* env = std::getenv("WHEELWEAR_SERVER"); env != nullptr && *env != '\0') return env;
  return "127.0.0.1:" + std::to_string(kDefaultPort);
}

namespace {

// Adds "authorization: Bearer <token>" to every call of the channel.
class BearerInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit BearerInterceptor(const std::string& token) : token_(token) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", "Bearer " + token_});
    }
    methods->Proceed();
  }

 private:
  std::string token_;
};

class BearerInterceptorFactory : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerInterceptorFactory(std::string token) : token_(std::move(token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo* /*info*/) override {
    return new BearerInterceptor(token_);
  }

 private:
  std::string token_;
};

std::string FromEnv(const std::string& flag, const char* name) {
  if (!flag.empty()) return flag;
  const char* env = std::getenv(name);
  return env != nullptr ? env : "";
}

std::string ReadOption(const std::string& option, const std::string& path) {
  try {
    return ReadFileOrThrow(path);
  } catch (const CommandError& e) {
    throw CommandError{e.exit_code, option + ": " + e.message};
  }
}

}  // namespace

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address,
                                           const GlobalOptions& global) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  const std::string ca = FromEnv(global.tls_ca, "WHEELWEAR_TLS_CA");
  if (!ca.empty()) {
    grpc::SslCredentialsOptions tls;
    tls.pem_root_certs = ReadOption("--tls-ca", ca);
    if (!global.tls_cert.empty() || !global.tls_key.empty()) {
      if (global.tls_cert.empty() || global.tls_key.empty()) {
        throw CommandError{kExitUsage, "--tls-cert and --tls-key: give both or neither"};
      }
      tls.pem_cert_chain = ReadOption("--tls-cert", global.tls_cert);
      tls.pem_private_key = ReadOption("--tls-key", global.tls_key);
    }
    credentials = grpc::SslCredentials(tls);
  }
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  const std::string token_file = FromEnv(global.token_file, "WHEELWEAR_TOKEN_FILE");
  if (!token_file.empty()) {
    std::string token = ReadOption("--token-file", token_file);
    token.erase(token.find_last_not_of(" \t\r\n") + 1);
    token.erase(0, token.find_first_not_of(" \t\r\n"));
    if (token.empty() || token.find_first_of(" \t\r\n") != std::string::npos) {
      throw CommandError{kExitUsage, "--token-file: " + token_file + " must hold one token"};
    }
    interceptors.push_back(std::make_unique<BearerInterceptorFactory>(token));
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  // Reconnect soon after a daemon restarts (gRPC's default backoff grows to 120 s), so that a
  // resumed watch or a retried call does not wait longer than the daemon took.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  // gRPC 1.51 reads min_reconnect_backoff_ms as the time one connection attempt may wait for
  // the server's SETTINGS frame (subchannel.cc, ParseArgsForBackoffValues); a loaded daemon
  // may take seconds, so an attempt waits as long as the call may: gRPC's 20 s, or --timeout.
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS,
              static_cast<int>(std::clamp(global.timeout_s * 1000.0, 20000.0, 3.6e6)));
  return grpc::experimental::CreateCustomChannelWithInterceptors(address, credentials, args,
                                                                 std::move(interceptors));
}

grpc::Status CheckHealth(grpc::Channel& channel, std::chrono::milliseconds timeout,
                         std::string* serving_status) {
  auto stub = grpc::health::v1::Health::NewStub(
      std::shared_ptr<grpc::ChannelInterface>(&channel, [](grpc::ChannelInterface*) {}));
  grpc::ClientContext context;
  context.set_deadline(Deadline(timeout));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  grpc::Status status = stub->Check(&context, request, &response);
  if (status.ok()) {
    *serving_status = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  }
  return status;
}

grpc::Status ListServices(grpc::Channel& channel, std::chrono::milliseconds timeout,
                          std::vector<std::string>* services) {
  grpc::GenericStub stub(
      std::shared_ptr<grpc::ChannelInterface>(&channel, [](grpc::ChannelInterface*) {}));
  grpc::ClientContext context;
  context.set_deadline(Deadline(timeout));
  grpc::CompletionQueue cq;
  auto call = stub.PrepareCall(
      &context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  // One operation at a time: start it, then wait for its completion on the queue.
  auto wait = [&cq]() {
    void* tag = nullptr;
    bool ok = false;
    return cq.Next(&tag, &ok) && ok;
  };

  google::protobuf::UnknownFieldSet request;
  request.AddLengthDelimited(kRequestListServices, "*");
  std::string request_bytes;
  request.SerializeToString(&request_bytes);
  grpc::Slice slice(request_bytes);
  grpc::ByteBuffer request_buffer(&slice, 1);
  grpc::ByteBuffer response_buffer;

  bool ok = false;
  call->StartCall(nullptr);
  if (wait()) {
    call->Write(request_buffer, nullptr);
    if (wait()) {
      call->WritesDone(nullptr);
      if (wait()) {
        call->Read(&response_buffer, nullptr);
        ok = wait();
      }
    }
  }
  grpc::Status status;
  call->Finish(&status, nullptr);
  wait();
  cq.Shutdown();
  void* tag = nullptr;
  bool drained = false;
  while (cq.Next(&tag, &drained)) {
  }
  if (!ok) {
    return status.ok() ? grpc::Status(grpc::StatusCode::UNKNOWN, "reflection stream ended early")
                       : status;
  }

  std::vector<grpc::Slice> slices;
  if (!response_buffer.Dump(&slices).ok()) {
    return {grpc::StatusCode::INTERNAL, "cannot read the reflection response"};
  }
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  google::protobuf::UnknownFieldSet response;
  if (!response.ParseFromString(bytes)) {
    return {grpc::StatusCode::INTERNAL, "malformed reflection response"};
  }
  for (int i = 0; i < response.field_count(); ++i) {
    const auto& field = response.field(i);
    if (field.type() != google::protobuf::UnknownField::TYPE_LENGTH_DELIMITED) continue;
    google::protobuf::UnknownFieldSet inner;
    if (!inner.ParseFromString(field.length_delimited())) continue;
    if (field.number() == kResponseError) {
      for (int j = 0; j < inner.field_count(); ++j) {
        if (inner.field(j).number() == kErrorResponseMessage) {
          return {grpc::StatusCode::UNKNOWN, inner.field(j).length_delimited()};
        }
      }
      return {grpc::StatusCode::UNKNOWN, "reflection error"};
    }
    if (field.number() != kResponseListServices) continue;
    for (int j = 0; j < inner.field_count(); ++j) {
      const auto& service = inner.field(j);
      if (service.number() != kListServiceResponseService ||
          service.type() != google::protobuf::UnknownField::TYPE_LENGTH_DELIMITED) {
        continue;
      }
      google::protobuf::UnknownFieldSet entry;
      if (!entry.ParseFromString(service.length_delimited())) continue;
      for (int k = 0; k < entry.field_count(); ++k) {
        if (entry.field(k).number() == kServiceResponseName) {
          services->push_back(entry.field(k).length_delimited());
        }
      }
    }
  }
  return grpc::Status::OK;
}

}  // namespace wheelwear::client
