#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>
#include <valvefsi/core/problem.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace valvefsi
{
  std::vector<std::string>
  split(const std::string &text, const char separator)
  {
    std::vector<std::string> pieces;
    std::stringstream        s(text);
    std::string              piece;
    while (std::getline(s, piece, separator))
      {
        const auto b = piece.find_first_not_of(" \t");
        const auto e = piece.find_last_not_of(" \t");
        if (b != std::string::npos)
          pieces.push_back(piece.substr(b, e - b + 1));
      }
    return pieces;
  }

  std::vector<double>
  parse_numbers(const std::string &text, const std::string &key)
  {
    std::vector<double> v;
    for (const auto &piece : split(text, ','))
      v.push_back(parse_double(piece, key));
    return v;
  }

  double
  parse_double(const std::string &text, const std::string &key)
  {
    std::size_t end = 0;
    double      v   = 0;
    try
      {
        v = std::stod(text, &end);
      }
    catch (...)
      {
        end = 0;
      }
    if (end == 0 || text.find_first_not_of(" \t", end) != std::string::npos || !std::isfinite(v))
      throw InputError("parameter '" + key + "': '" + text + "' is not a finite number");
    return v;
  }

  Eigen::Vector3d
  parse_vector(const std::string &text, const std::string &key)
  {
    const auto pieces = split(text, ',');
    if (pieces.size() != 3)
      throw InputError("parameter '" + key + "': expected three comma-separated numbers, got '" +
                       text + "'");
    return {parse_double(pieces[0], key),
            parse_double(pieces[1], key),
            parse_double(pieces[2], key)};
  }

  std::vector<std::pair<std::string, std::string>>
  parse_pairs(const std::string &text, const std::string &key)
  {
    std::vector<std::pair<std::string, std::string>> result;
    for (const auto &item : split(text, ';'))
      {
        const auto colon = item.find(':');
        if (colon == std::string::npos)
          throw InputError("parameter '" + key + "': entry '" + item +
                           "' lacks the ':' between its two parts");
        const auto a = split(item.substr(0, colon), '\n');
        const auto b = split(item.substr(colon + 1), '\n');
        if (a.empty() || b.empty())
          throw InputError("parameter '" + key + "': entry '" + item + "' has an empty part");
        result.emplace_back(a[0], b[0]);
      }
    return result;
  }

  std::vector<int>
  parse_ids(const std::string &text, const std::string &key)
  {
    std::vector<int> ids;
    for (const auto &piece : split(text, ','))
      {
        const double v = parse_double(piece, key);
        if (v < 0 || v != std::floor(v))
          throw InputError("parameter '" + key + "': '" + piece + "' is not a boundary id");
        ids.push_back(static_cast<int>(v));
      }
    return ids;
  }

  std::map<std::string, std::function<void(dealii::ParameterHandler &)>> &
  ModuleParameters::list()
  {
    static std::map<std::string, std::function<void(dealii::ParameterHandler &)>> l;
    return l;
  }

  bool
  ModuleParameters::add(const std::string                              &module,
                        std::function<void(dealii::ParameterHandler &)> f)
  {
    list()[module] = std::move(f);
    return true;
  }

  void
  ModuleParameters::declare_all(dealii::ParameterHandler &prm)
  {
    for (const auto &[name, f] : list())
      f(prm);
  }

  namespace
  {
    std::string &
    scene_directory_storage()
    {
      static std::string directory = ".";
      return directory;
    }
  } // namespace

  const std::string &
  scene_directory()
  {
    return scene_directory_storage();
  }

  void
  set_scene_directory(const std::string &directory)
  {
    scene_directory_storage() = directory.empty() ? "." : directory;
  }

  std::string
  relative_to(const std::string &directory, const std::string &file)
  {
    const std::filesystem::path p(file);
    return p.is_relative() ? (std::filesystem::path(directory) / p).string() : file;
  }

  void
  declare_global_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("dimension",
                      "3",
                      dealii::Patterns::Integer(2, 3),
                      "Space dimension of the scene (2 or 3). Shells live in 3D.");
    prm.declare_entry("problem",
                      "shell static",
                      dealii::Patterns::Selection(ProblemRegistry::instance().names()),
                      ProblemRegistry::instance().documentation("problem this scene solves"));
    prm.declare_entry("output directory",
                      "",
                      dealii::Patterns::Anything(),
                      "Where the run writes its files. Empty: output/<scene name>, the scene name "
                      "being the parameter file name without extension.");
    prm.declare_entry("test mode",
                      "false",
                      dealii::Patterns::Bool(),
                      "Deterministic screen output for the test suite: no timings, no paths, no "
                      "progress estimates.");
    prm.declare_entry("timer output",
                      "true",
                      dealii::Patterns::Bool(),
                      "Print a TimerOutput summary at the end of the run (off in test mode).");
  }
} // namespace valvefsi
