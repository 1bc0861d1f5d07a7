#include "server/sweep_expansion.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>

#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

#include "api/jobspec.h"
#include "server/request_checks.h"

namespace wheelwear::server {
namespace {

// A whole number as a JSON integer (so that integer fields such as track.seed take it, and its
// label reads "2", not "2.0"); any other as it is.
nlohmann::json Number(double x) {
  if (std::floor(x) == x && std::abs(x) < 9.0e15) return static_cast<std::int64_t>(x);
  return x;
}

// A count for a message: whole up to 1e15, else in three significant digits (never the
// int64 overflow of a cast).
std::string CountText(double n) {
  if (n < 1e15) return std::to_string(static_cast<long long>(n));
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", n);
  return text;
}

// The values one sweep parameter takes, as JSON; empty on success, else the reason.
std::optional<std::string> ParameterValues(const v1::SweepParameter& p, size_t limit,
                                           std::vector<nlohmann::json>* out) {
  if (p.values().values_size() > 0) {
    for (const auto& v : p.values().values()) {
      std::string text;
      if (!google::protobuf::util::MessageToJsonString(v, &text).ok()) return "values: unreadable";
      nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_number()) j = Number(j.get<double>());
      if (!j.is_number() && !j.is_string() && !j.is_boolean()) {
        return "values: must be numbers, strings or booleans (got " + text + ")";
      }
      out->push_back(std::move(j));
    }
    return std::nullopt;
  }
  const auto& r = p.range();
  if (!(r.step() > 0)) {
    return "range.step: must be > 0 (got " + std::to_string(r.step()) + "); give values or a range";
  }
  if (!(r.stop() >= r.start())) return "range.stop: must not be below range.start";
  const double n = std::floor((r.stop() - r.start()) / r.step() + 1e-9) + 1;
  if (n > static_cast<double>(limit)) {
    return "range: " + CountText(n) + " values, more than the limit of " + std::to_string(limit);
  }
  for (int i = 0; i < static_cast<int>(n); ++i) {
    // To 12 significant digits: 0.1 + 2 x 0.1 is 0.3 here, not 0.30000000000000004.
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", r.start() + i * r.step());
    out->push_back(Number(std::strtod(text, nullptr)));
  }
  return std::nullopt;
}

// Sets the dotted `path` of a JSON object, making objects on the way.
void SetPath(nlohmann::json* root, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = root;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot - start);
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    if (!(*node)[key].is_object()) (*node)[key] = nlohmann::json::object();
    node = &(*node)[key];
    start = dot + 1;
  }
}

std::string LabelText(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// Each parameter's values, checked: paths given once and not reserved, at most `limit` in all.
grpc::Status CollectValues(const v1::SubmitSweepRequest& request, size_t limit,
                           std::vector<std::vector<nlohmann::json>>* values, size_t* combinations) {
  std::set<std::string> paths;
  double count = 1;
  for (int i = 0; i < request.parameters_size(); ++i) {
    const auto& p = request.parameters(i);
    const std::string field = "parameters[" + std::to_string(i) + "]";
    if (p.path().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, field + ".path: is empty"};
    if (p.path() == "sweep" || !paths.insert(p.path()).second) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              field + ".path: \"" + p.path() + "\" is given twice or is reserved"};
    }
    values->emplace_back();
    if (auto error = ParameterValues(p, limit, &values->back())) {
      return {grpc::StatusCode::INVALID_ARGUMENT, field + "." + *error};
    }
    count *= static_cast<double>(values->back().size());
  }
  if (count > static_cast<double>(limit)) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "parameters: " + CountText(count) +
                                                    " combinations, more than the limit of " +
                                                    std::to_string(limit)};
  }
  *combinations = static_cast<size_t>(count);
  return grpc::Status::OK;
}

}  // namespace

grpc::Status ExpandSweep(const v1::SubmitSweepRequest& request, size_t limit,
                         const std::string& sweep_id, const SpecCheck& check,
                         std::vector<v1::Job>* jobs) {
  std::vector<std::vector<nlohmann::json>> values;
  size_t combinations = 0;
  if (grpc::Status s = CollectValues(request, limit, &values, &combinations); !s.ok()) return s;
  std::string base_text;
  google::protobuf::util::JsonPrintOptions print;
  print.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(request.base(), &base_text, print).ok()) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "base: cannot be written as JSON"};
  }
  const nlohmann::json base = nlohmann::json::parse(base_text);
  std::vector<size_t> at(values.size(), 0);
  for (size_t n = 0; n < combinations; ++n) {
    nlohmann::json spec_json = base;
    v1::Job job;
    *job.mutable_labels() = request.labels();
    (*job.mutable_labels())["sweep"] = sweep_id;
    std::string what;
    for (size_t k = 0; k < values.size(); ++k) {
      const std::string& path = request.parameters(static_cast<int>(k)).path();
      const auto& v = values[k][at[k]];
      SetPath(&spec_json, path, v);
      (*job.mutable_labels())[path] = LabelText(v);
      what += (what.empty() ? "" : ", ") + path + "=" + LabelText(v);
    }
    const std::string field = "combination " + std::to_string(n) + " (" + what + "): ";
    if (auto error = api::ParseCaseJson(spec_json.dump(), job.mutable_spec())) {
      return {grpc::StatusCode::INVALID_ARGUMENT, field + *error};
    }
    if (grpc::Status s = check(job.spec(), field + "spec."); !s.ok()) return s;
    job.set_job_id(NewId("j"));
    jobs->push_back(std::move(job));
    for (size_t k = values.size(); k-- > 0;) {  // the odometer
      if (++at[k] < values[k].size()) break;
      at[k] = 0;
    }
  }
  return grpc::Status::OK;
}

}  // namespace wheelwear::server
