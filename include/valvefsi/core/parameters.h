// Small parsers for list-valued parameters, with messages that name the parameter.
#ifndef valvefsi_core_parameters_h
#define valvefsi_core_parameters_h

#include <Eigen/Dense>

#include <string>
#include <utility>
#include <vector>

namespace valvefsi
{
  /// Split at @p separator and trim; empty pieces are dropped.
  std::vector<std::string>
  split(const std::string &text, char separator);

  /// "x, y, z" -> vector; @p key names the parameter in the error message.
  Eigen::Vector3d
  parse_vector(const std::string &text, const std::string &key);

  /// "a, b, c" -> numbers; @p key names the parameter in the error message.
  std::vector<double>
  parse_numbers(const std::string &text, const std::string &key);

  /// A number with the parameter named in the error message.
  double
  parse_double(const std::string &text, const std::string &key);

  /// "a : b ; c : d" -> {(a,b), (c,d)}.
  std::vector<std::pair<std::string, std::string>>
  parse_pairs(const std::string &text, const std::string &key);

  /// Comma-separated non-negative integers.
  std::vector<int>
  parse_ids(const std::string &text, const std::string &key);
} // namespace valvefsi

#endif
