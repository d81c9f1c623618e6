// The one way `comotctl server ...` commands call comotd: Call (deadline, token, error mapping),
// CallAllPages for the paged List methods, and CallAndPrint, which prints the response as its
// protobuf JSON mapping under --json (the same mapping as comotd's HTTP front end) or as a table.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <google/protobuf/message.h>

#include "clients/comotctl/commands.h"
#include "clients/comotctl/server_connection.h"

namespace comot::cli {

// What every server command shares: the connection flags (filled in while parsing) and the global
// flags. The connection opens on first use, after parsing.
class ServerSession {
 public:
  explicit ServerSession(const GlobalOptions& global) : global_(global) {}

  ConnectionOptions& options() { return options_; }
  bool json() const { return global_.json; }
  const ServerConnection& connection();

 private:
  const GlobalOptions& global_;
  ConnectionOptions options_;
  std::optional<ServerConnection> connection_;
};
using SessionPtr = std::shared_ptr<ServerSession>;

// A generated stub's blocking unary method, e.g. &comot::v1::LibraryService::Stub::GetPlatform.
template <typename Stub, typename Request, typename Response>
using UnaryMethod = grpc::Status (Stub::*)(grpc::ClientContext*, const Request&, Response*);

// Calls `method` within --timeout; a failure becomes ServerError.
template <typename Stub, typename Request, typename Response>
Response Call(ServerSession& session, UnaryMethod<Stub, Request, Response> method, const Request& request) {
  Stub stub(session.connection().channel());
  grpc::ClientContext context;
  session.connection().Prepare(context, CallLength::kUnary);
  Response response;
  const grpc::Status status = (stub.*method)(&context, request, &response);
  if (!status.ok()) throw ServerError(status);
  return response;
}

// Every page of a paged List method merged into one response (repeated fields concatenate), so a
// listing is complete whatever the server's page size.
template <typename Stub, typename Request, typename Response>
Response CallAllPages(ServerSession& session, UnaryMethod<Stub, Request, Response> method, Request request) {
  Response all;
  do {
    const Response page = Call(session, method, request);
    request.set_page_token(page.next_page_token());
    all.MergeFrom(page);
  } while (!request.page_token().empty());
  return all;
}

// The protobuf JSON mapping of `message` on one line.
std::string MessageJson(const google::protobuf::Message& message);

// With --json prints MessageJson(message), otherwise render().
void Print(const ServerSession& session, const google::protobuf::Message& message,
           const std::function<std::string()>& render);

// Call, then Print with `render(response)` for the table form.
template <typename Stub, typename Request, typename Response, typename Render>
void CallAndPrint(ServerSession& session, UnaryMethod<Stub, Request, Response> method, const Request& request,
                  Render render) {
  const Response response = Call(session, method, request);
  Print(session, response, [&] { return render(response); });
}

}  // namespace comot::cli
