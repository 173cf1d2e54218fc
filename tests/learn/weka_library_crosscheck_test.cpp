// Our library-backed Random Forest, k-NN (IBk), SMO and MLP against WEKA 3.6's classifiers of
// the same name and settings (Debian's weka.jar), on the same ARFF training and test files:
// F1 of class 1 ("good") within 0.03 of WEKA's (issue 5). The data is SYNTHETIC (tree_data.h).
// The printed figures go into docs/learning.md.
#include "learn/tree_data.h"
#include "prehend/learn/evaluate.h"
#include "support/test_support.h"
#include "support/weka.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace prehend::test {
namespace {

class WekaLibrary : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("weka_library_");
    train_ = new learn::Dataset(synthetic_grasps(2400, 11));
    test_ = new learn::Dataset(synthetic_grasps(600, 12));
    write_test_arff(dir_->path("train.arff"), *train_);
    write_test_arff(dir_->path("test.arff"), *test_);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete train_;
    delete test_;
  }

  void compare(const std::string& ours_name, const std::string& weka_class,
               const std::vector<std::string>& weka_options) {
    auto ours = learn::make_classifier(ours_name);
    ours->fit(train_->X, train_->y);
    const learn::BinaryMetrics m = learn::binary_metrics(test_->y, ours->predict_proba(test_->X, 2));
    const weka::Evaluation w = weka::evaluate(weka_class, weka_options, dir_->path("train.arff"),
                                              dir_->path("test.arff"), dir_->dir());
    std::printf("[crosscheck] %s: ours P %.4f R %.4f F1 %.4f AUC %.4f | WEKA P %.4f R %.4f F1 %.4f AUC %.4f\n",
                ours_name.c_str(), m.precision, m.recall, m.f1, m.auc, w.class1.precision,
                w.class1.recall, w.class1.f_measure, w.class1.roc_area);
    EXPECT_NEAR(m.f1, w.class1.f_measure, 0.03) << ours_name;
  }

  static TempDir* dir_;
  static learn::Dataset* train_;
  static learn::Dataset* test_;
};
TempDir* WekaLibrary::dir_ = nullptr;
learn::Dataset* WekaLibrary::train_ = nullptr;
learn::Dataset* WekaLibrary::test_ = nullptr;

TEST_F(WekaLibrary, RandomForestMatchesWeka) {
  if (!weka::available()) GTEST_SKIP() << "java or weka.jar missing (scripts/install-deps)";
  compare("random-forest", "weka.classifiers.trees.RandomForest", {"-I", "100", "-K", "0", "-S", "1"});
}

TEST_F(WekaLibrary, KnnMatchesIBk) {
  if (!weka::available()) GTEST_SKIP() << "java or weka.jar missing (scripts/install-deps)";
  compare("knn", "weka.classifiers.lazy.IBk", {"-K", "1"});
}

TEST_F(WekaLibrary, SmoMatchesWekaSmo) {
  if (!weka::available()) GTEST_SKIP() << "java or weka.jar missing (scripts/install-deps)";
  compare("smo", "weka.classifiers.functions.SMO", {"-C", "1.0", "-M"});
}

TEST_F(WekaLibrary, MlpMatchesMultilayerPerceptron) {
  if (!weka::available()) GTEST_SKIP() << "java or weka.jar missing (scripts/install-deps)";
  compare("mlp", "weka.classifiers.functions.MultilayerPerceptron",
          {"-L", "0.3", "-M", "0.2", "-N", "500", "-H", "a"});
}

}  // namespace
}  // namespace prehend::test
