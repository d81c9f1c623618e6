#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/recognition/dataset_generator.h"
#include "engine/recognition/evaluation.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/recognition/window_scoring.h"
#include "tests/unit/test_params.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

class KnowledgeBaseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    DatasetSpec spec;
    spec.seed = 5;
    spec.target_rows = 150'000;
    spec.arena = {100, 700.0, 700.0};
    spec.max_start_tick = 300;
    data_ = new GeneratedDataset(std::move(GenerateDataset(spec)).value());
    KnowledgeBaseTraining training;
    training.target_leaves = 15;
    kb_ = new KnowledgeBase(std::move(TrainKnowledgeBase(data_->train, training)).value());
  }
  static void TearDownTestSuite() {
    delete kb_;
    delete data_;
  }
  static GeneratedDataset* data_;
  static KnowledgeBase* kb_;
};
GeneratedDataset* KnowledgeBaseTest::data_ = nullptr;
KnowledgeBase* KnowledgeBaseTest::kb_ = nullptr;

TEST(Reward, MapsTheStructuredFractionOntoMinusFiveToFive) {
  EXPECT_DOUBLE_EQ(Reward(0.0), -5.0);
  EXPECT_DOUBLE_EQ(Reward(0.5), 0.0);
  EXPECT_DOUBLE_EQ(Reward(1.0), 5.0);
  EXPECT_DOUBLE_EQ(Reward(0.8), 3.0);
}

TEST_F(KnowledgeBaseTest, IsPrunedToTheTargetAndRecognisesHeldOutWindows) {
  EXPECT_LE(kb_->tree().LeafCount(), 15);
  EXPECT_GE(kb_->tree().LeafCount(), 2);
  const Evaluation e = Evaluate(*kb_, data_->test);
  EXPECT_EQ(e.rows.total(), data_->test.rows());
  EXPECT_EQ(e.windows.total(), static_cast<int64_t>(data_->test.windows.size()));
  EXPECT_GT(e.windows.accuracy(), 0.8);  // far above the 0.5 of a balanced coin
  EXPECT_GT(e.rows.accuracy(), 0.7);
}

TEST_F(KnowledgeBaseTest, JsonRoundTripGivesIdenticalPredictions) {
  const std::string json = kb_->ToJson();
  Result<KnowledgeBase> back = KnowledgeBase::FromJson(json);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->Hash(), kb_->Hash());
  EXPECT_EQ(back->ToJson(), json);
  Rng rng(1);
  for (int i = 0; i < 100'000; ++i) {
    float row[kRawFeatureCount];
    for (float& v : row) v = static_cast<float>(rng.Uniform(-10.0, 60.0));
    ASSERT_EQ(back->Classify(row), kb_->Classify(row));
  }
}

TEST_F(KnowledgeBaseTest, RejectsEditedOrForeignFiles) {
  nlohmann::json json = nlohmann::json::parse(kb_->ToJson());
  json["rules"][0]["then"] = 1 - json["rules"][0]["then"].get<int>();
  json["rules"][0]["class"] = json["rules"][0]["then"] == 1 ? "structured" : "unstructured";
  Result<KnowledgeBase> edited = KnowledgeBase::FromJson(json.dump());
  ASSERT_FALSE(edited.ok());
  EXPECT_THAT(edited.status().message(), HasSubstr("does not match its rules"));

  json = nlohmann::json::parse(kb_->ToJson());
  json["view"] = "polar";
  EXPECT_THAT(KnowledgeBase::FromJson(json.dump()).status().message(), HasSubstr("unknown view 'polar'"));
  json = nlohmann::json::parse(kb_->ToJson());
  json["format"] = "something else";
  EXPECT_THAT(KnowledgeBase::FromJson(json.dump()).status().message(), HasSubstr("'format'"));
  EXPECT_THAT(KnowledgeBase::FromJson("{not json").status().message(), HasSubstr("not valid JSON"));
}

TEST_F(KnowledgeBaseTest, WindowScoresAgreeWithTheClassifier) {
  BoidSimulator a({}, testing::School(), 3), b({}, testing::School(), 3);
  Rater rater{RaterConfig{}};
  const WindowScore score = ScoreWindow(a, *kb_, rater, 10);
  std::vector<double> features;
  double structured = 0;
  for (int t = 0; t < 10; ++t) {
    b.Step(&features);
    structured += kb_->StructuredFraction(features);
  }
  EXPECT_DOUBLE_EQ(score.structured_fraction, structured / 10);
  EXPECT_DOUBLE_EQ(score.reward, Reward(structured / 10));
  EXPECT_EQ(score.start_tick, 0);
  EXPECT_EQ(a.tick(), 10);
}

}  // namespace
}  // namespace comot
