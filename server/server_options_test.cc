// comotd's flags: defaults, parsing, and validation messages that name the flag.
#include "server/server_options.h"

#include <gtest/gtest.h>

namespace comot::server {
namespace {

const std::string kCert = std::string(COMOT_SERVER_TESTDATA) + "/localhost.crt";
const std::string kKey = std::string(COMOT_SERVER_TESTDATA) + "/localhost.key";

ServerOptions Parse(std::vector<std::string> args) {
  CLI::App app("comotd");
  ServerOptions options;
  AddServerOptions(&app, &options);
  args.insert(args.begin(), "comotd");
  std::vector<const char*> argv;
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return options;
}

std::string Problem(const ServerOptions& options) {
  const Status status = ValidateServerOptions(options);
  return status.ok() ? "" : status.message();
}

TEST(ServerOptionsTest, DefaultsAreValid) {
  const ServerOptions options = Parse({});
  EXPECT_EQ(options.grpc_listen, "127.0.0.1:50051");
  EXPECT_EQ(options.http_listen, "127.0.0.1:8080");
  EXPECT_EQ(options.db_path, "./var/comot.db");
  EXPECT_EQ(options.data_dir, "");
  EXPECT_FALSE(options.allow_anonymous_reads);
  EXPECT_FALSE(options.tls());
  EXPECT_EQ(options.log_level, "info");
  EXPECT_EQ(Problem(options), "");
}

TEST(ServerOptionsTest, ParsesEveryFlag) {
  const ServerOptions options =
      Parse({"--grpc-listen", "[::1]:6000", "--http-listen=0.0.0.0:6001", "--db", "/tmp/c.db", "--data-dir",
             COMOT_SERVER_TESTDATA, "--token-file", kCert, "--allow-anonymous-reads", "--tls-cert", kCert,
             "--tls-key", kKey, "--log-level", "debug"});
  EXPECT_EQ(options.grpc_listen, "[::1]:6000");
  EXPECT_EQ(options.http_listen, "0.0.0.0:6001");
  EXPECT_EQ(options.db_path, "/tmp/c.db");
  EXPECT_EQ(options.data_dir, COMOT_SERVER_TESTDATA);
  EXPECT_TRUE(options.allow_anonymous_reads);
  EXPECT_TRUE(options.tls());
  EXPECT_EQ(options.log_level, "debug");
  EXPECT_EQ(Problem(options), "");
}

TEST(ServerOptionsTest, HelpListsTheFlags) {
  CLI::App app("comotd");
  ServerOptions options;
  AddServerOptions(&app, &options);
  const std::string help = app.help();
  for (const char* flag : {"--grpc-listen", "--http-listen", "--db", "--data-dir", "--token-file",
                           "--allow-anonymous-reads", "--tls-cert", "--tls-key", "--log-level"}) {
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
  }
  EXPECT_NE(help.find("127.0.0.1:50051"), std::string::npos);
}

TEST(ServerOptionsTest, ValidationNamesTheBadFlag) {
  auto with = [](auto change) {
    ServerOptions options;
    change(options);
    return Problem(options);
  };
  EXPECT_EQ(with([](ServerOptions& o) { o.grpc_listen = "50051"; }).rfind("--grpc-listen:", 0), 0u);
  EXPECT_EQ(with([](ServerOptions& o) { o.grpc_listen = "host:99999"; }).rfind("--grpc-listen:", 0), 0u);
  EXPECT_EQ(with([](ServerOptions& o) { o.grpc_listen = "unix:/run/comotd.sock"; }), "");
  EXPECT_NE(with([](ServerOptions& o) { o.http_listen = "[::1]:8080"; }).find("no IPv6"), std::string::npos);
  EXPECT_EQ(with([](ServerOptions& o) { o.http_listen = "localhost:8080"; }).rfind("--http-listen:", 0), 0u);
  EXPECT_NE(with([](ServerOptions& o) { o.http_listen = o.grpc_listen; }).find("same address"), std::string::npos);
  EXPECT_EQ(with([](ServerOptions& o) { o.db_path = ""; }).rfind("--db:", 0), 0u);
  EXPECT_EQ(with([](ServerOptions& o) { o.data_dir = "/nonexistent"; }).rfind("--data-dir:", 0), 0u);
  EXPECT_EQ(with([](ServerOptions& o) { o.token_file = "/nonexistent/token"; }).rfind("--token-file:", 0), 0u);
  EXPECT_EQ(with([](ServerOptions& o) { o.tls_cert_file = kCert; }), "--tls-key: TLS needs both --tls-cert and --tls-key");
  EXPECT_EQ(with([](ServerOptions& o) { o.tls_key_file = kKey; }), "--tls-cert: TLS needs both --tls-cert and --tls-key");
  EXPECT_EQ(with([](ServerOptions& o) {
              o.tls_cert_file = "/nonexistent.crt";
              o.tls_key_file = kKey;
            }).rfind("--tls-cert: cannot read", 0),
            0u);
  EXPECT_EQ(with([](ServerOptions& o) { o.log_level = "loud"; }).rfind("--log-level:", 0), 0u);
}

}  // namespace
}  // namespace comot::server
