#pragma once
// Typed errors for bad input and broken contracts.
//
// Bad input (a scenario, URDF, mesh, frame folder, config or CLI value) throws
// InputError naming the file, the field and what is wrong with the value.
// Expected algorithm outcomes (no plane found, IK unreachable) are not errors:
// they come back as results with a status and a reason.

#include <stdexcept>
#include <string>
#include <vector>

namespace singulate {

/// One problem with user input: where it is and what is wrong.
struct Problem {
  std::string file;     ///< path of the file, or "<cli>" / "<memory>"
  std::string field;    ///< dotted path of the field, e.g. "camera.fx"; may be empty
  std::string message;  ///< what is wrong, including the offending value
  std::string str() const;
};

/// Bad input. what() reads "file: field: message" (one line per problem).
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Problem> problems);
  InputError(std::string file, std::string field, std::string message);
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
};

/// Raised when the simulation leaves its valid state (non-finite values, bodies
/// through the table, runaway speeds). Callers may record it and go on.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Collects problems so that a validator can report all of them at once.
class Problems {
 public:
  void add(std::string file, std::string field, std::string message);
  /// Adds a problem when `ok` is false; returns ok.
  bool check(bool ok, const std::string& file, const std::string& field, std::string message);
  /// Adds "must be in [lo, hi] <unit>, got <value>" unless lo <= value <= hi (NaN fails); returns
  /// whether it held. Every numeric setting has such a range: its ends bound the work it causes.
  bool checkRange(double value, double lo, double hi, const std::string& file, const std::string& field,
                  const std::string& unit = "");
  void append(const Problems& other);
  bool empty() const { return list_.empty(); }
  const std::vector<Problem>& list() const { return list_; }
  /// Throws InputError with every problem collected, if there is any.
  void throwIfAny() const;

 private:
  std::vector<Problem> list_;
};

/// The dotted path of `name` below `path`: "path.name", or `name` when path is empty.
std::string joinFieldPath(const std::string& path, const std::string& name);

/// The problems of one config section: its fields are named `path`.field in `file`.
///
///   ProblemScope s(problems, file, "push_planner");
///   s.checkRange(boundary_samples, 3, 360, "boundary_samples");  // "push_planner.boundary_samples"
class ProblemScope {
 public:
  ProblemScope(Problems* problems, std::string file, std::string path)
      : problems_(problems), file_(std::move(file)), path_(std::move(path)) {}

  /// The dotted path of a field of this section (for a nested section's validate).
  std::string field(const std::string& name) const { return joinFieldPath(path_, name); }
  void add(const std::string& name, std::string message);
  bool check(bool ok, const std::string& name, std::string message);
  bool checkRange(double value, double lo, double hi, const std::string& name, const std::string& unit = "");

 private:
  Problems* problems_;
  std::string file_;
  std::string path_;
};

}  // namespace singulate
