// muParser expressions of scenes, checked when the scene is read.
#ifndef valvefsi_core_expression_h
#define valvefsi_core_expression_h

#include <deal.II/base/function_parser.h>

#include <map>
#include <memory>
#include <string>

namespace valvefsi
{
  /**
   * A deal.II FunctionParser for @p expression (components separated by ';') in the
   * comma-separated @p variables (the last one is time if @p time_dependent). deal.II compiles
   * muParser expressions on first use, so the function is evaluated once here (at the origin,
   * time 0): a syntax error, an unknown name or a wrong number of components is an InputError
   * naming the parameter @p key now, not a failure in the middle of a run.
   */
  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_function(const std::string                   &expression,
                 unsigned int                         n_components,
                 const std::string                   &variables,
                 bool                                 time_dependent,
                 const std::string                   &key,
                 const std::map<std::string, double> &constants = {});
} // namespace valvefsi

#endif
