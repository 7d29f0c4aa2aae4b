#include "candidate_scoring.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <mutex>
#include <thread>
#include <type_traits>

#include "trussplan/io/truss_file.hpp"
#include "usage_error.hpp"

namespace trussplan::apps {

using ordered_json = nlohmann::ordered_json;

namespace {

/// "3" -> {3}; "2-5" -> {2, 3, 4, 5}.
std::vector<long long> parse_range(const std::string& spec, const std::string& field) {
  auto whole = [&](const std::string& text) {
    std::size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() || v < 0) {
      throw UsageError("candidate " + spec + ": \"" + field +
                       "\" is not a non-negative integer or range A-B");
    }
    return v;
  };
  const std::size_t dash = field.find('-');
  if (dash == std::string::npos) return {whole(field)};
  const long long lo = whole(field.substr(0, dash));
  const long long hi = whole(field.substr(dash + 1));
  if (hi < lo || hi - lo > 10000) {
    throw UsageError("candidate " + spec + ": range " + field + " is empty or too long");
  }
  std::vector<long long> out;
  for (long long v = lo; v <= hi; ++v)
    out.push_back(v);
  return out;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t at = 0;
  while (true) {
    const std::size_t next = text.find(separator, at);
    parts.push_back(text.substr(at, next == std::string::npos ? std::string::npos : next - at));
    if (next == std::string::npos) return parts;
    at = next + 1;
  }
}

/// Every combination of the fields' values, in order (the last field varies fastest).
void for_each_combination(const std::vector<std::vector<long long>>& fields,
                          const std::function<void(const std::vector<int>&)>& f) {
  std::vector<int> values(fields.size());
  std::function<void(std::size_t)> go = [&](std::size_t k) {
    if (k == fields.size()) {
      f(values);
      return;
    }
    for (long long v : fields[k]) {
      values[k] = static_cast<int>(v);
      go(k + 1);
    }
  };
  go(0);
}

}  // namespace

void add_candidates(const std::string& arg, LargeFace large, std::vector<Candidate>& out) {
  const std::size_t colon = arg.find(':');
  const std::string family = colon == std::string::npos ? "" : arg.substr(0, colon);
  static const std::vector<std::string> kFamilies = {"hexagon", "trimmed", "strip", "triangle",
                                                     "random"};
  if (std::find(kFamilies.begin(), kFamilies.end(), family) == kFamilies.end()) {
    // "hexagn:2" is more likely a misspelt family than a file with a colon in its name.
    if (!family.empty() && !std::filesystem::exists(arg)) {
      throw UsageError("candidate " + arg + ": no such file, and \"" + family +
                       "\" is not a family: use hexagon, trimmed, strip, triangle or random");
    }
    out.push_back({arg, io::read_truss_file(arg)});  // InputError for a bad file
    return;
  }
  std::vector<std::string> fields = split(arg.substr(colon + 1), ':');
  if (family == "strip") {
    const std::vector<std::string> wl = fields.size() == 1 ? split(fields[0], 'x') : fields;
    fields = wl;
  }
  const std::size_t want = family == "hexagon" || family == "triangle" ? 1
                           : family == "random"                        ? 3
                                                                       : 2;
  if (fields.size() != want) {
    throw UsageError("candidate " + arg + ": expected " +
                     (family == "hexagon"    ? std::string("hexagon:RINGS")
                      : family == "triangle" ? std::string("triangle:SIDE")
                      : family == "trimmed"  ? std::string("trimmed:RINGS:CORNERS")
                      : family == "strip"    ? std::string("strip:WIDTHxLENGTH")
                                             : std::string("random:RINGS:UNITS:SEED")) +
                     ", each number or range A-B");
  }
  std::vector<std::vector<long long>> values;
  for (const std::string& f : fields)
    values.push_back(parse_range(arg, f));
  for_each_combination(values, [&](const std::vector<int>& v) {
    std::string spec;
    try {
      if (family == "hexagon") {
        spec = fmt::format("hexagon:{}", v[0]);
        out.push_back({spec, generate::hexagon(v[0], large)});
      } else if (family == "triangle") {
        spec = fmt::format("triangle:{}", v[0]);
        out.push_back({spec, generate::triangle(v[0], large)});
      } else if (family == "trimmed") {
        spec = fmt::format("trimmed:{}:{}", v[0], v[1]);
        out.push_back({spec, generate::trimmed_hexagon(v[0], v[1], large)});
      } else if (family == "strip") {
        spec = fmt::format("strip:{}x{}", v[0], v[1]);
        out.push_back({spec, generate::parallelogram(v[0], v[1], large)});
      } else {
        spec = fmt::format("random:{}:{}:{}", v[0], v[1], v[2]);
        out.push_back({spec, generate::random_hexagon_subset(
                                 v[0], v[1], static_cast<std::uint64_t>(v[2]), large)});
      }
    } catch (const ModelError& e) {
      throw UsageError("candidate " + spec + ": " + e.problem());
    }
  });
}

namespace {

/// The status word of a candidate's row.
std::string status_word(const CandidateScore& r, bool started) {
  if (!started) return "not-started";
  switch (r.status) {
    case RunStatus::Complete:
      return "ok";
    case RunStatus::OutOfTime:
      return "over-time-budget";
    case RunStatus::OutOfMemory:
      return "over-memory-budget";
    case RunStatus::Interrupted:
      return "interrupted";
  }
  return "?";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos &&
      (s.empty() || (s.front() != ' ' && s.back() != ' '))) {
    return s;
  }
  std::string out = "\"";
  for (char c : s)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

template <typename T>
std::string csv_value(const std::optional<T>& v) {
  if (!v) return "";
  if constexpr (std::is_same_v<T, bool>) {
    return *v ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return *v;
  } else {
    return fmt::format("{}", *v);
  }
}

template <typename T>
ordered_json json_value(const std::optional<T>& v) {
  return v ? ordered_json(*v) : ordered_json();
}

}  // namespace

std::optional<double> reported_optimum(const CandidateScore& s, CostTerm t) {
  const auto& v = s.optimum[index_of(t)];
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

std::string optimum_column(CostTerm t) {
  return std::string("optimum_") + to_string(t) + "_" + unit_of(t);
}

std::string scores_csv(const std::vector<ScoreRow>& rows, const std::vector<CostTerm>& terms) {
  std::vector<std::string> header = {"candidate",
                                     "name",
                                     "status",
                                     "stopped_in",
                                     "tasks",
                                     "units",
                                     "struts",
                                     "assemblable",
                                     "first_pieces",
                                     "assemblable_first_pieces",
                                     "complete_sequences",
                                     "alive_states",
                                     "reachable_states",
                                     "dead_ends",
                                     "dead_end_fraction"};
  for (CostTerm t : terms)
    header.push_back(optimum_column(t));
  for (const char* h : {"score", "seconds", "peak_bytes"})
    header.emplace_back(h);
  std::string out;
  for (std::size_t k = 0; k < header.size(); ++k)
    out += (k ? "," : "") + header[k];
  out += "\n";
  for (const ScoreRow& r : rows) {
    const CandidateScore& s = r.score;
    std::vector<std::string> f = {r.candidate,
                                  r.name,
                                  r.status,
                                  r.problem,
                                  std::to_string(s.tasks),
                                  std::to_string(s.units),
                                  std::to_string(s.struts),
                                  csv_value(s.assemblable),
                                  csv_value(s.first_pieces),
                                  csv_value(s.assemblable_first_pieces),
                                  csv_value(s.complete_sequences),
                                  csv_value(s.alive_states),
                                  csv_value(s.reachable_states),
                                  csv_value(s.dead_ends),
                                  csv_value(s.dead_end_fraction)};
    for (CostTerm t : terms)
      f.push_back(csv_value(reported_optimum(s, t)));
    f.push_back(csv_value(s.score));
    f.push_back(r.status == "not-started" ? "" : fmt::format("{}", s.seconds));
    f.push_back(r.status == "not-started" ? "" : std::to_string(s.peak_bytes));
    for (std::size_t k = 0; k < f.size(); ++k)
      out += (k ? "," : "") + csv_field(f[k]);
    out += "\n";
  }
  return out;
}

ordered_json scores_json(const std::vector<ScoreRow>& rows, const std::vector<CostTerm>& terms,
                         int threads, double seconds) {
  ordered_json j;
  j["format"] = "trussplan-scores";
  j["version"] = 1;
  j["score_definition"] =
      "probability that choosing every task uniformly among the feasible ones completes the "
      "truss (docs/scoring.md)";
  auto& t = j["terms"] = ordered_json::array();
  for (CostTerm term : terms)
    t.push_back(to_string(term));
  j["threads"] = threads;
  j["seconds"] = seconds;
  auto& list = j["candidates"] = ordered_json::array();
  for (const ScoreRow& r : rows) {
    const CandidateScore& s = r.score;
    ordered_json c;
    c["candidate"] = r.candidate;
    c["name"] = r.name;
    c["status"] = r.status;
    c["stopped_in"] = r.problem;
    c["tasks"] = s.tasks;
    c["units"] = s.units;
    c["struts"] = s.struts;
    c["assemblable"] = json_value(s.assemblable);
    c["first_pieces"] = json_value(s.first_pieces);
    c["assemblable_first_pieces"] = json_value(s.assemblable_first_pieces);
    c["complete_sequences"] = json_value(s.complete_sequences);  // decimal: it passes 2^64
    c["alive_states"] = json_value(s.alive_states);
    c["reachable_states"] = json_value(s.reachable_states);
    c["dead_ends"] = json_value(s.dead_ends);
    c["dead_end_fraction"] = json_value(s.dead_end_fraction);
    ordered_json optimum;
    for (CostTerm term : terms)
      optimum[optimum_column(term).substr(8)] = json_value(reported_optimum(s, term));
    c["optimum"] = optimum;
    c["score"] = json_value(s.score);
    c["seconds"] = r.status == "not-started" ? ordered_json() : ordered_json(s.seconds);
    c["peak_bytes"] = r.status == "not-started" ? ordered_json() : ordered_json(s.peak_bytes);
    list.push_back(std::move(c));
  }
  return j;
}

namespace {

/// Reports the batch's progress (candidates done) from any worker, one at a time.
class SharedProgress {
 public:
  SharedProgress(ProgressObserver* observer, std::size_t total) : observer_(observer) {
    if (observer_ != nullptr) observer_->begin("scoring", total);
  }
  ~SharedProgress() {
    if (observer_ != nullptr) observer_->end();
  }
  void one_done() {
    std::lock_guard lock(mutex_);
    ++done_;
    if (observer_ != nullptr) observer_->advance(done_);
  }

 private:
  ProgressObserver* observer_;
  std::mutex mutex_;
  std::uint64_t done_ = 0;
};

}  // namespace

ScoreBatch score_candidates(const std::vector<Candidate>& candidates,
                            const ScoreBatchOptions& options, ProgressObserver* observer) {
  ScoreBatch batch;
  batch.threads = std::max(1, std::min<int>(options.threads, static_cast<int>(candidates.size())));
  const std::size_t candidate_memory =
      options.candidate_max_memory_bytes != 0
          ? options.candidate_max_memory_bytes
          : options.overall.max_memory_bytes / static_cast<std::size_t>(batch.threads);
  const Budget& overall = options.overall;
  std::vector<ScoreRow>& rows = batch.rows;
  rows.resize(candidates.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> internal_error{false};
  SharedProgress progress(observer, candidates.size());
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < candidates.size();) {
      ScoreRow& row = rows[k];
      row.candidate = candidates[k].spec;
      const Structure& s = *candidates[k].structure;
      row.name = s.name();
      row.score.tasks = s.task_count();
      row.score.units = static_cast<int>(s.units().size());
      row.score.struts = static_cast<int>(s.struts().size());
      const RunStatus before = overall.check_time();
      if (before != RunStatus::Complete) {
        row.status = status_word(row.score, false);
        row.problem = std::string("the batch was stopped: ") + to_string(before);
        progress.one_done();
        continue;
      }
      ScoreOptions so;
      so.terms = options.terms;
      so.dead_ends = options.dead_ends;
      so.threads = std::max(1, options.threads / batch.threads);  // the cores left over
      so.budget.max_memory_bytes = candidate_memory;
      so.budget.max_resident_bytes = overall.max_resident_bytes;
      so.budget.interrupt = overall.interrupt;
      so.budget.deadline = overall.deadline;
      if (options.candidate_time_limit > 0.0) {
        const auto own = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(options.candidate_time_limit));
        if (!so.budget.deadline || own < *so.budget.deadline) so.budget.deadline = own;
      }
      try {
        const CostEvaluator costs(s, options.facility);
        row.score = score_candidate(costs, so);
        row.status = status_word(row.score, true);
        if (row.score.status != RunStatus::Complete) row.problem = row.score.stopped_in;
      } catch (const std::length_error& e) {
        row.status = "too-large";
        row.problem = e.what();
      } catch (const std::exception& e) {
        row.status = "error";
        row.problem = e.what();
        internal_error = true;
      }
      progress.one_done();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < batch.threads; ++t)
    pool.emplace_back(work);
  work();
  for (std::thread& t : pool)
    t.join();
  batch.internal_error = internal_error;
  return batch;
}

}  // namespace trussplan::apps
