#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/expression.h>

#include <sstream>
#include <vector>

namespace valvefsi
{
  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_function(const std::string                   &expression,
                 const unsigned int                   n_components,
                 const std::string                   &variables,
                 const bool                           time_dependent,
                 const std::string                   &key,
                 const std::map<std::string, double> &constants)
  {
    std::vector<std::string> components;
    {
      // keep empty pieces out, but count separators faithfully
      std::stringstream s(expression);
      std::string       piece;
      while (std::getline(s, piece, ';'))
        components.push_back(piece);
    }
    if (components.size() != n_components)
      throw InputError("parameter '" + key + "': '" + expression + "' has " +
                       std::to_string(components.size()) + " components separated by ';', " +
                       std::to_string(n_components) + " expected");
    auto f = std::make_unique<dealii::FunctionParser<dim>>(n_components);
    try
      {
        f->initialize(variables, components, constants, time_dependent);
        // muParser compiles lazily: evaluate once so that errors surface now
        f->set_time(0);
        for (unsigned int c = 0; c < n_components; ++c)
          f->value(dealii::Point<dim>(), c);
      }
    catch (const std::exception &x)
      {
        throw InputError("parameter '" + key + "': cannot evaluate '" + expression +
                         "' (variables " + variables + "): " + exception_message(x));
      }
    return f;
  }

  template std::unique_ptr<dealii::FunctionParser<1>>
  parse_function<1>(const std::string &,
                    unsigned int,
                    const std::string &,
                    bool,
                    const std::string &,
                    const std::map<std::string, double> &);
  template std::unique_ptr<dealii::FunctionParser<2>>
  parse_function<2>(const std::string &,
                    unsigned int,
                    const std::string &,
                    bool,
                    const std::string &,
                    const std::map<std::string, double> &);
  template std::unique_ptr<dealii::FunctionParser<3>>
  parse_function<3>(const std::string &,
                    unsigned int,
                    const std::string &,
                    bool,
                    const std::string &,
                    const std::map<std::string, double> &);
} // namespace valvefsi
