// Bearer-token checks: who may do what, where the token comes from, and that errors never repeat it.
#include "server/auth.h"

#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace comot::server {
namespace {

constexpr const char* kToken = "s3cret-token";

TEST(AuthTest, MutatingCallsNeedTheRightToken) {
  const Authenticator auth(kToken, /*allow_anonymous_reads=*/true);
  EXPECT_TRUE(auth.Check(Access::kMutate, "Bearer s3cret-token").ok());
  EXPECT_TRUE(auth.Check(Access::kMutate, "bearer   s3cret-token ").ok());  // scheme is case-insensitive

  const grpc::Status missing = auth.Check(Access::kMutate, "");
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(missing.error_message().find("authorization: Bearer <token>"), std::string::npos);

  for (const char* wrong : {"Bearer s3cret-toke", "Bearer s3cret-token2", "Bearer x", "Basic czNjcmV0"}) {
    const grpc::Status status = auth.Check(Access::kMutate, wrong);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << wrong;
    EXPECT_EQ(status.error_message().find(kToken), std::string::npos) << status.error_message();
  }
}

TEST(AuthTest, ReadsAreOpenOnlyWithTheFlag) {
  const Authenticator open_reads(kToken, true);
  EXPECT_TRUE(open_reads.Check(Access::kRead, "").ok());
  const Authenticator closed_reads(kToken, false);
  const grpc::Status status = closed_reads.Check(Access::kRead, "");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(status.error_message().find("--allow-anonymous-reads"), std::string::npos);
  EXPECT_TRUE(closed_reads.Check(Access::kRead, "Bearer s3cret-token").ok());
  EXPECT_TRUE(closed_reads.Check(Access::kOpen, "").ok());
}

TEST(AuthTest, WithoutATokenNothingThatNeedsOneIsAllowed) {
  const Authenticator none("", false);
  const grpc::Status status = none.Check(Access::kMutate, "Bearer anything");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(status.error_message().find("none is configured"), std::string::npos) << status.error_message();
  EXPECT_FALSE(none.Check(Access::kMutate, "Bearer ").ok());
}

TEST(AuthTest, LoadsTheTokenFromAFileOrTheEnvironment) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "comot_auth_test.token";
  std::ofstream(file) << "  from-file\n";
  std::filesystem::permissions(file, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  Result<Authenticator> loaded = Authenticator::Load(file.string(), false);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_TRUE(loaded->Check(Access::kMutate, "Bearer from-file").ok());

  std::ofstream(file) << "\n";
  EXPECT_FALSE(Authenticator::Load(file.string(), false).ok());
  std::filesystem::remove(file);
  EXPECT_FALSE(Authenticator::Load(file.string(), false).ok());

  ::setenv("COMOT_TOKEN", "from-env", 1);
  loaded = Authenticator::Load("", true);
  ::unsetenv("COMOT_TOKEN");
  ASSERT_TRUE(loaded.ok());
  EXPECT_TRUE(loaded->has_token());
  EXPECT_TRUE(loaded->allow_anonymous_reads());
  EXPECT_TRUE(loaded->Check(Access::kMutate, "Bearer from-env").ok());
  EXPECT_FALSE(Authenticator::Load("", false)->has_token());
}

TEST(AuthTest, ConstantTimeEqualsComparesWholeStrings) {
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("ab", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("abcd", "abc"));
  EXPECT_FALSE(ConstantTimeEquals(std::string("ab\0", 3), "ab"));
}

}  // namespace
}  // namespace comot::server
