// The constructors behind make_classifier (src/learn/registry.cpp), one per classifier, each in
// its own file. `params` holds only the keys the caller overrides; each factory fills in its
// defaults (WEKA 3.6's where WEKA has the classifier) and throws InputError for an unknown key
// or a bad value.
#pragma once

#include "prehend/learn/classifier.h"

#include <memory>

namespace prehend::learn {

// Libraries behind our interface (src/learn/opencv_classifiers.cpp, knn.cpp, smo.cpp, xgb.cpp).
std::unique_ptr<Classifier> make_random_forest(const nlohmann::json& params);  // "random-forest"
std::unique_ptr<Classifier> make_mlp(const nlohmann::json& params);            // "mlp"
std::unique_ptr<Classifier> make_knn(const nlohmann::json& params);            // "knn" (IBk)
std::unique_ptr<Classifier> make_smo(const nlohmann::json& params);            // "smo" (LIBSVM)
std::unique_ptr<Classifier> make_xgboost(const nlohmann::json& params);        // "xgboost"

// Our own, as WEKA 3.6 builds them (src/learn/j48.cpp, nbtree.cpp, bayes_net.cpp).
std::unique_ptr<Classifier> make_j48(const nlohmann::json& params);        // "j48" (C4.5)
std::unique_ptr<Classifier> make_nbtree(const nlohmann::json& params);     // "nbtree"
std::unique_ptr<Classifier> make_bayes_net(const nlohmann::json& params);  // "bayes-net"

}  // namespace prehend::learn
