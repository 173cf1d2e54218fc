#include "prehend/data/stats_json.h"

namespace prehend::data {

nlohmann::json stats_json(const DatabaseStats& st) {
  using nlohmann::json;
  json out;
  out["models"] = st.models;
  out["annotators"] = st.annotators;
  out["labels"] = {{"good", st.good},
                   {"bad", st.bad},
                   {"flagged", st.flagged},
                   {"total", st.good + st.bad + st.flagged}};
  out["region_labels"] = st.region_labels;
  out["mean_seconds"] = st.mean_seconds;
  json models = json::array();
  for (const auto& m : st.per_model)
    models.push_back({{"id", m.model_id},
                      {"name", m.name},
                      {"good", m.good},
                      {"bad", m.bad},
                      {"flagged", m.flagged},
                      {"drawn", m.drawn},
                      {"region_labels", m.region_labels}});
  out["per_model"] = models;
  json annotators = json::array();
  for (const auto& a : st.per_annotator)
    annotators.push_back({{"id", a.annotator_id},
                          {"handle", a.handle},
                          {"careless", a.careless ? json(*a.careless) : json(nullptr)},
                          {"good", a.good},
                          {"bad", a.bad},
                          {"flagged", a.flagged},
                          {"mean_seconds", a.mean_seconds}});
  out["per_annotator"] = annotators;
  const Agreement& ag = st.agreement;
  out["agreement"] = {{"tolerance_rel", ag.tolerance_rel},
                      {"label_pairs", ag.label_pairs},
                      {"agreeing", ag.agreeing},
                      {"groups", ag.groups},
                      {"rate", ag.rate},
                      {"kappa", ag.kappa ? json(*ag.kappa) : json(nullptr)}};
  return out;
}

}  // namespace prehend::data
