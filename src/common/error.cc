#include "common/error.h"

#include <fmt/format.h>

namespace singulate {
namespace {

std::string joinProblems(const std::vector<Problem>& problems) {
  std::string out;
  for (const Problem& p : problems) {
    if (!out.empty()) out += '\n';
    out += p.str();
  }
  return out;
}

}  // namespace

std::string Problem::str() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (!field.empty()) out += ": " + field;
  out += ": " + message;
  return out;
}

InputError::InputError(std::vector<Problem> problems)
    : std::runtime_error(joinProblems(problems)), problems_(std::move(problems)) {}

InputError::InputError(std::string file, std::string field, std::string message)
    : InputError(std::vector<Problem>{Problem{std::move(file), std::move(field), std::move(message)}}) {}

void Problems::add(std::string file, std::string field, std::string message) {
  list_.push_back(Problem{std::move(file), std::move(field), std::move(message)});
}

bool Problems::check(bool ok, const std::string& file, const std::string& field, std::string message) {
  if (!ok) add(file, field, std::move(message));
  return ok;
}

bool Problems::checkRange(double value, double lo, double hi, const std::string& file, const std::string& field,
                          const std::string& unit) {
  const bool ok = value >= lo && value <= hi;
  if (!ok)
    add(file, field, fmt::format("must be in [{}, {}]{}{}, got {}", lo, hi, unit.empty() ? "" : " ", unit, value));
  return ok;
}

std::string joinFieldPath(const std::string& path, const std::string& name) {
  return path.empty() ? name : path + "." + name;
}

void ProblemScope::add(const std::string& name, std::string message) {
  problems_->add(file_, field(name), std::move(message));
}

bool ProblemScope::check(bool ok, const std::string& name, std::string message) {
  return problems_->check(ok, file_, field(name), std::move(message));
}

bool ProblemScope::checkRange(double value, double lo, double hi, const std::string& name, const std::string& unit) {
  return problems_->checkRange(value, lo, hi, file_, field(name), unit);
}

void Problems::append(const Problems& other) {
  list_.insert(list_.end(), other.list_.begin(), other.list_.end());
}

void Problems::throwIfAny() const {
  if (!list_.empty()) throw InputError(list_);
}

}  // namespace singulate
