// `prehend batch`: the two-hand prediction of `prehend predict` (twohand::predict, same options
// and seed, so the same grasps) for every model of a catalogue, in worker threads and, when
// started by mpirun or srun, over MPI ranks that rank 0 feeds one model at a time. Per model:
// <out>/<id>.json (predict's JSON), <id>.png (predict's picture) and <id>.batch.json (the
// input's SHA-256 and the options: a model whose sidecar matches is skipped on the next run).
// Rank 0 writes <out>/summary.csv and <out>/index.html. A model that fails is recorded with its
// error and the batch goes on. docs/batch.md.
#pragma once

#include "prehend/batch/catalogue.h"
#include "prehend/twohand/predict.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace prehend::batch {

enum class Progress { Auto, Line, Log, Quiet };  // Auto: Line on a terminal, Log otherwise

struct BatchOptions {
  std::string out_dir;                      // created when missing
  std::string classifier_file;              // a model file of prehend train
  twohand::PredictOptions predict;          // as prehend predict; threads 0: cores / workers
  std::optional<std::string> unit;          // for entries without one (files without a unit)
  std::string up = "+y";                    // for entries without one
  std::string front = "+z";                 // for entries without one
  double deflection_rel = 1e-3;             // CAD tessellation, as prehend predict --deflection
  bool fit_box = false;                     // as prehend predict --fit-box
  unsigned workers = 1;                     // models at a time per process (0: all cores)
  bool force = false;                       // recompute models whose results are up to date
  Progress progress = Progress::Auto;       // on stderr, rank 0 only
};

enum class Status { Done, Skipped, Failed };
const char* status_name(Status status);  // "done", "skipped", "failed"

/// What happened to one model.
struct ModelOutcome {
  std::size_t index = 0;        // in the catalogue
  std::string id, path;
  Status status = Status::Failed;
  std::string error;            // Failed: the one-line message prehend predict would print
  std::string fit;              // "ok", "too small", "too large" (Done, Skipped)
  std::size_t grasps = 0;
  double best_probability = 0.0;  // of rank 1 (0 without grasps)
  double seconds = 0.0;           // wall time of this model in this run
  int rank = 0;                   // MPI rank that handled it (0 without MPI)
  unsigned worker = 0;            // worker thread within that rank
};
nlohmann::json to_json(const ModelOutcome& outcome);
ModelOutcome outcome_from_json(const nlohmann::json& j);

struct BatchSummary {
  bool root = true;                    // false on MPI ranks other than 0 (they hold no outcomes)
  int ranks = 1;                       // MPI ranks (1 without MPI)
  unsigned workers = 1;                // worker threads per rank
  std::vector<ModelOutcome> outcomes;  // catalogue order (root only)
  std::size_t done = 0, skipped = 0, failed = 0;
  double seconds = 0.0;
};

/// The options that decide a result (not threads or workers, which do not change it), with the
/// classifier file's SHA-256: stored in each sidecar and compared on resume.
nlohmann::ordered_json options_key(const BatchOptions& options, const CatalogueEntry& entry,
                                   const std::string& classifier_sha256);

/// Runs the batch. Under MPI (built with it and started by mpirun/srun) every rank calls this
/// with the same catalogue and options; rank 0 coordinates, works too, and writes the summary.
/// Throws InputError before any model runs for a classifier file that cannot be used, a bad
/// option or an output folder that cannot be created; per-model errors go into the summary.
BatchSummary run_batch(const std::vector<CatalogueEntry>& catalogue, const BatchOptions& options);

/// <out>/summary.csv: id, status, fit, grasps, best_probability, seconds, rank, worker, json,
/// png, path, error (RFC 4180 quoting).
void write_summary_csv(const std::string& path, const BatchSummary& summary);
/// <out>/index.html: one card per model with its picture, status and best probability, and a
/// link to its JSON; failures with their error. Static: opens from the folder with no server.
void write_index_html(const std::string& path, const BatchSummary& summary);

}  // namespace prehend::batch
